# expect: controllers[1].kind: required
name: missing_kind
controllers:
  - {name: a, kind: ctc}
  - {name: b}
