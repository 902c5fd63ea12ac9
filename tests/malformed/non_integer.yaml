# expect: sim.substeps: must be an integer, got '2.5'
name: non_integer
sim:
  mode: sampled
  substeps: 2.5
