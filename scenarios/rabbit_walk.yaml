# RABBIT (docs/MODEL.md §1) walking 50 steps under the paper's uncertainty, with
# the post-impact blend. RABBIT's heavier legs (doubled by the uncertainty law)
# carry it to 1.2-1.4 m/s with the paper robot's upright torso, and then the
# friction cone (mu = 0.7) breaks after the impacts. The torso leaning back
# 0.6 rad keeps it at 1.08-1.18 m/s, with the contact valid for every controller
# (docs/WALKING.md, "A second robot").
name: rabbit_walk
description: "RABBIT: CTC, classical SMC and hybrid WNN-SMC walking 50 steps, paper uncertainty, post-impact blend"
model: rabbit
uncertainty: paper
gait:
  kind: phase
  step_length_m: 0.38
  hip_height_m: 0.72
  clearance_m: 0.05
  torso_angle_rad: -0.6
initial:
  phase_rate_per_s: 2.2
controllers:
  - name: ctc
    kind: ctc
    ctc: {kp: 1000, kd: 500}
  - name: smc
    kind: smc
    smc: {lambda1: 500, lambda2: 10, k: 200, phi: 0.1}
  - name: hybrid_smc
    kind: hybrid_smc
    smc: {lambda1: 500, lambda2: 10, k: 200, phi: 0.1, lambda_c: 0.1, lambda_e: 0.001}
walk:
  steps: 50
  max_time_s: 80
  dt_s: 0.001
  mu: 0.7
  post_impact_blend_tau: 0.4
