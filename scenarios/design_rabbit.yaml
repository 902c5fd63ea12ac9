# A periodic walking gait for RABBIT (docs/MODEL.md §1), designed by hybrid zero
# dynamics (docs/DESIGN.md). The solver starts from an upright phase gait (torso
# -0.07 rad, as the paper robot's): the torso's lean is the optimiser's, not a
# hand-found one, and the friction cone (mu = 0.5 in the design, 0.7 in the walk)
# is a constraint of the orbit.
#   biped design scenarios/design_rabbit.yaml --out out/design_rabbit
#   biped run out/design_rabbit/walk.yaml
name: design_rabbit
description: "RABBIT: HZD gait, 0.38 m steps, min int |u|^2 dt / L, stable orbit, no hand-found torso lean"
model: rabbit
design:
  step_length_m: 0.38
  degree: 6
  intervals: 20
  cost: {torque_sq: 1}
  constraints:
    min_normal_force_N: 30
    mu: 0.5
    clearance_m: 0.03
    torque_limit_Nm: 150
    max_map_slope: 0.9
  start: {hip_height_m: 0.72, clearance_m: 0.05, torso_angle_rad: -0.07}
walk: {steps: 50, mu: 0.7}
