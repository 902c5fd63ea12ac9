# expect: sim.torque_limit[2]: must be > 0 (use .inf for none), got 0
name: torque_limit_zero
sim:
  torque_limit: [50, 50, 0, 50]
