# The paper's parameter errors (masses, lengths, time-varying torso mass) but
# no external disturbance torque: separates the two sources of Upsilon.
name: uncertainty_no_disturbance
description: "paper's parameter uncertainty, disturbance torque off"
uncertainty:
  base: paper
  disturbance: none
