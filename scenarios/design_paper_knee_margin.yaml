# design_paper.yaml with a knee margin (docs/DESIGN.md section 9): both knees kept at
# least 0.2 rad from straight along the orbit (design_paper.yaml: 0.05 rad), the rest the same.
#   biped design scenarios/design_paper_knee_margin.yaml --out out/design_paper_knee_margin
name: design_paper_knee_margin
description: "paper robot: design_paper.yaml with both knees kept 0.2 rad from straight"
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
    joint_lower_rad: [0.2, -3, -10, 0.2]
  # The solver starts from the phase gait of scenarios/walk.yaml, fitted.
  start: {hip_height_m: 0.58, clearance_m: 0.08, torso_angle_rad: -0.07}
walk: {steps: 50, mu: 0.7}
