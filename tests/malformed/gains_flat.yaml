# expect: controllers[0].phi: gains go under 'smc:' (controllers[0].smc.phi)
name: gains_flat
controllers:
  - {name: hyb, kind: hybrid_smc, phi: 0.05}
