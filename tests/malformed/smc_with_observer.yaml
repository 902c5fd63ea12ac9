# expect: controllers[0].smc.wnn: not used by kind smc
name: smc_with_observer
controllers:
  - {name: s, kind: smc, smc: {wnn: {nodes: 8}}}
