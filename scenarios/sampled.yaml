# The paper's experiment with a digital controller: torque computed at 1 kHz and
# held (zero-order hold), plant integrated with 4 RK4 sub-steps per sample.
name: sampled
description: "paper's experiment, sampled 1 kHz controller with zero-order hold"
sim:
  mode: sampled
  dt_s: 0.001
  substeps: 4
