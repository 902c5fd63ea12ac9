# The nominal robot is the true robot: no parameter error, no disturbance.
# A perfect-model CTC then tracks the reference to integration accuracy.
name: no_uncertainty
description: "all three controllers on the nominal robot (no uncertainty, no disturbance)"
uncertainty: none
