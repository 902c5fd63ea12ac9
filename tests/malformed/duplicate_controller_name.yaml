# expect: controllers[1].name: duplicate controller name 'same' (also controllers[0])
name: duplicate_controller_name
controllers:
  - {name: same, kind: ctc}
  - {name: same, kind: smc}
