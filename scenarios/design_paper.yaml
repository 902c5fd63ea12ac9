# A periodic walking gait for the paper's robot, designed by hybrid zero dynamics
# (docs/DESIGN.md): the four joints' outputs as degree-6 Bezier polynomials of the
# stance leg's angle, impact invariant, minimising int |u|^2 dt per metre with the
# stance foot's force inside a friction cone of mu = 0.5 (the walk's is 0.7).
#   biped design scenarios/design_paper.yaml --out out/design_paper
#   biped run out/design_paper/walk.yaml
name: design_paper
description: "paper robot: HZD gait, 0.30 m steps, min int |u|^2 dt / L, stable orbit"
model: paper
design:
  step_length_m: 0.30
  degree: 6
  intervals: 20
  cost: {torque_sq: 1}
  constraints:
    min_normal_force_N: 20
    mu: 0.5
    clearance_m: 0.03
    torque_limit_Nm: 150
    max_map_slope: 0.9
  # The solver starts from the phase gait of scenarios/walk.yaml, fitted.
  start: {hip_height_m: 0.58, clearance_m: 0.08, torso_angle_rad: -0.07}
walk: {steps: 50, mu: 0.7}
