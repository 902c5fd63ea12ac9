# The paper's experiment on a second robot: RABBIT (Chevallereau et al., IEEE CSM
# 2003; docs/MODEL.md §1), legs 0.8 m against the paper's 0.634 m, link inertias
# 6-40x the paper's. The paper's uncertainty law and disturbance, the paper's
# gains, one single-support step; the gait scaled to RABBIT's legs (x 1.26 in
# length, x 1.12 in time).
name: rabbit
description: "RABBIT: CTC vs classical SMC vs hybrid WNN-SMC, paper's uncertainty, one step"
model: rabbit
uncertainty: paper
gait:
  step_length_m: 0.38
  period_s: 0.67
  hip_height_m: 0.75
  clearance_m: 0.05
  torso_angle_rad: 0.0
  pendulum_length_m: 0.83
sim:
  mode: continuous
  dt_s: 0.001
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
