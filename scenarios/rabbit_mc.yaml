# The Monte Carlo of paper_mc.yaml on the second robot, RABBIT (scenarios/rabbit.yaml):
# the same distributions of every uncertainty factor and disturbance, RABBIT's
# model and its scaled gait, 2000 robots.
#   biped mc scenarios/rabbit_mc.yaml --out out/rabbit_mc
name: rabbit_mc
description: "RABBIT: the paper's experiment, every uncertainty factor randomised as in paper_mc.yaml"
campaign:
  runs: 2000
  seed: 1
model: rabbit
gait:
  step_length_m: 0.38
  period_s: 0.67
  hip_height_m: 0.75
  clearance_m: 0.05
  torso_angle_rad: 0.0
  pendulum_length_m: 0.83
uncertainty:
  mass_factor:
    - {uniform: [1.5, 2.5]}
    - {uniform: [1.5, 2.5]}
    - {uniform: [0.8, 1.2]}
    - {uniform: [1.5, 2.5]}
    - {uniform: [1.5, 2.5]}
  length_factor:
    - {normal: {mean: 1.1, std: 0.03}}
    - {normal: {mean: 1.1, std: 0.03}}
    - {normal: {mean: 1.1, std: 0.03}}
    - {normal: {mean: 1.1, std: 0.03}}
    - {normal: {mean: 1.1, std: 0.03}}
  torso_mass_amplitude: {uniform: [0.0, 0.4]}
  disturbance:
    - {amplitude_Nm: {uniform: [0.2, 0.6]}, omega_radps: {uniform: [5, 15]}, phase_rad: 0}
    - {amplitude_Nm: {uniform: [0.05, 0.15]}, omega_radps: {uniform: [5, 15]}, phase_rad: 1.5707963267948966}
    - {amplitude_Nm: {uniform: [0.1, 0.3]}, omega_radps: {uniform: [5, 15]}, phase_rad: 0}
    - {amplitude_Nm: {uniform: [0.1, 0.3]}, omega_radps: {uniform: [5, 15]}, phase_rad: 1.5707963267948966}
    - {amplitude_Nm: {uniform: [0.15, 0.45]}, omega_radps: {uniform: [5, 15]}, phase_rad: 0}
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
    smc:
      lambda1: 500
      lambda2: 10
      k: 200
      phi: 0.1
      lambda_c: 0.1
      lambda_e: 0.001
      wnn: {nodes: 4, seed: 1}
