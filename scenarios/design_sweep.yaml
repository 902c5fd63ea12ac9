# Ten RABBIT gaits (docs/DESIGN.md §10), one per walking speed at 0.38 m steps, designed
# by hybrid zero dynamics as design_rabbit.yaml is; each value starts IPOPT from the
# previous value's solution (`--cold`: every one from the fitted start, for comparison).
#   biped design scenarios/design_sweep.yaml --out out/design_sweep
#   biped run out/design_sweep/speed_mps_0.5/walk.yaml
name: design_sweep
description: "RABBIT: HZD gaits at 10 speeds, 0.38 m steps, min int |u|^2 dt / L, warm-started along the sweep"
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
sweep:
  key: speed_mps
  values: [0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75]
