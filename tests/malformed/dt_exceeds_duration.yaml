# expect: sim.dt_s: must not exceed duration_s = 0.01, got 0.1
name: dt_exceeds_duration
sim:
  dt_s: 0.1
  duration_s: 0.01
