# expect: sim.torque_limit: must be a number, got 'inf' (write infinity as .inf)
name: torque_limit_inf_word
sim:
  torque_limit: inf
