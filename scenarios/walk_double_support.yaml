# scenarios/walk_uncertain_blend.yaml (paper uncertainty, hybrid WNN-SMC, post-impact
# blend) with a double-support phase in every step (docs/WALKING.md, "Double support").
# The hip's middle 15 % of each step's travel around the touchdown is walked with both
# feet down: the swing foot lands at rest (two-foot touchdown, no energy lost), the
# single support is symmetric about the stance foot, and the double support, where the
# robot is fully actuated, brakes or pushes the hip to 0.6 m/s (|a| <= 1 m/s^2): that is
# what holds the speed now that the impacts remove nothing. Both feet push inside the
# friction cone (mu = 0.7) throughout, in single and double support. Contact is exact
# (docs/WALKING.md, "Exact contact"): the true robot's longer legs land the foot slightly
# early, and the rigid touchdown lifts the rear foot; the feet then hop (micro-flights of
# nanometres) and slide (tens of nanometres) for ~0.1 ms until both stick, each impact
# and force a solution of the friction LCP, all reported in steps.csv and summary.json.
name: walk_double_support
description: paper uncertainty, phase reference with double support, hybrid WNN-SMC, post-impact blend, 50 steps
uncertainty: paper
gait:
  kind: phase
  step_length_m: 0.30
  hip_height_m: 0.60
  clearance_m: 0.04
  torso_angle_rad: -0.07
  double_support_fraction: 0.15
  double_support_hip_speed_mps: 0.6
initial:
  phase_rate_per_s: 2.5
controllers:
  - name: hybrid_smc
    kind: hybrid_smc
    smc: {lambda1: 500, lambda2: 10, k: 200, phi: 0.1, lambda_c: 0.1, lambda_e: 0.001}
walk:
  steps: 50
  max_time_s: 60
  dt_s: 0.001
  mu: 0.7
  post_impact_blend_tau: 0.4
