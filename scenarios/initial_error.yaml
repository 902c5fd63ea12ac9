# The robot starts off the reference: 0.05 rad on every actuated joint and
# 0.2 rad/s on the hip joints; shows each controller's convergence.
name: initial_error
description: "paper's experiment started 0.05 rad off the reference"
initial:
  q_offset: [0, 0.05, -0.05, 0.05, 0.05]
  dq_offset: [0, 0, 0.2, -0.2, 0]
