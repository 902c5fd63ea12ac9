# The fair tuned comparison (docs/TUNING.md), hybrid_smc: the hybrid WNN-SMC (eq. 8-16): the SMC's lambda1, lambda2, k, phi and the WNN's learning rate lambda_C (eqs. 15-16).
# The same for all four files: 1 kHz sampled control (the torque held between
# samples, as a digital controller), the 32 robots of paper_mc.yaml's uncertainty
# (campaign seed 1, samples 0..31), cost p95 over the robots of the worst joint's
# max error, every robot completing with its contact valid and every torque
# within 150 N m, PSO with 16 particles, budget 200, seed 1.
#   biped tune scenarios/tune_fair_hybrid_smc.yaml --out out/tune_fair_hybrid_smc
name: tune_fair_hybrid_smc
description: "fair tuned comparison: hybrid_smc at 1 kHz over paper_mc's robots"
campaign:
  seed: 1
tune:
  controller: hybrid_smc
  robots: 32
  algorithm: pso
  budget: 200
  seed: 1
  parameters:
    smc.lambda1: {min: 10, max: 5000, scale: log}
    smc.lambda2: {min: 0.1, max: 500, scale: log}
    smc.k: {min: 1, max: 2000, scale: log}
    smc.phi: {min: 0.001, max: 1, scale: log}
    smc.lambda_c: {min: 0.001, max: 10000000, scale: log}
  objectives: [p95(max_abs_error)]
  constraints:
    contact_valid: true
    max_torque_Nm: 150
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
  - name: hybrid_smc
    kind: hybrid_smc
    smc: {lambda1: 500, lambda2: 10, k: 200, phi: 0.1, lambda_c: 0.1, lambda_e: 0.001, wnn: {nodes: 4, seed: 1}}
