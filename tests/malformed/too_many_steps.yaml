# expect: sim.duration_s: at most 1e+07 integration steps per run
name: too_many_steps
sim:
  dt_s: 1e-6
  duration_s: 50
