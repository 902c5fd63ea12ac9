# The single step of scenarios/rabbit.yaml on RABBIT as Westervelt et al. (CRC
# 2007) and FROST's five_link_walker give it (docs/MODEL.md §1): the 2003 masses,
# inertias and legs, but the COMs 0.24 m above the hip (torso), 0.11 m below the
# hip (femurs), 0.24 m below the knee (tibias), and a 0.63 m torso. The paper's
# uncertainty law and disturbance, the paper's gains, the gait of rabbit.yaml.
# FROST's motors too: --set model.rotor.inertia_kgm2=3.32e-4 --set model.rotor.gear_ratio=50
name: rabbit_book
description: "RABBIT (Westervelt et al. 2007): CTC vs classical SMC vs hybrid WNN-SMC, paper's uncertainty, one step"
model: rabbit_book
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
