# expect: sim.mode: must be 'continuous' or 'sampled', got 'sample' (did you mean 'sampled'?)
name: bad_mode
sim:
  mode: sample
