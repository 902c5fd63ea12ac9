# What sliding mode buys at 1 kHz (docs/RESULTS.md §4): the paper's classical SMC
# and CTC at its boundary-layer gains (the PID it equals inside the layer: Kp =
# lambda2 + lambda1 k / Phi = 1000010, Kd = lambda1 + k / Phi = 2500, Ki = lambda2 k /
# Phi = 20000), both sampled at 1 kHz with the torque held, on 1000 robots of
# paper_mc.yaml's uncertainty. In continuous mode the two give the same error to 7
# digits; sampled, the matched CTC's loop is marginally unstable and only the SMC's
# saturated switch bounds it.
#   biped mc scenarios/paper_mc_sampled_matched.yaml --threads 2
name: paper_mc_sampled_matched
description: "classical SMC against CTC at its boundary-layer gains, 1 kHz sampled, paper_mc's robots"
campaign:
  runs: 1000
  seed: 1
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
  mode: sampled
  dt_s: 0.001
controllers:
  - name: smc
    kind: smc
    smc: {lambda1: 500, lambda2: 10, k: 200, phi: 0.1}
  - name: ctc_matched
    kind: ctc
    ctc: {kp: 1000010, kd: 2500, ki: 20000}
