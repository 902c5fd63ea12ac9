# expect: controllers[0].smc.phi: must be > 0, got 0
name: phi_zero
controllers:
  - {name: hyb, kind: hybrid_smc, smc: {phi: 0}}
