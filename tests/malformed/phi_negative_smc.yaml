# expect: controllers[1].smc.phi: must be > 0, got -0.1
name: phi_negative_smc
controllers:
  - {name: ctc, kind: ctc}
  - {name: smc, kind: smc, smc: {phi: -0.1}}
