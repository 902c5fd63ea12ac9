# Tuning classical SMC over the uncertain robots of paper_mc.yaml (docs/TUNING.md):
# lambda1, lambda2, k and the boundary layer phi of eq. (8)-(12), searched by
# PSO in log scale, cost the 95th percentile over 32 robots of the worst joint's
# max tracking error, every robot completing with its stance contact valid and
# no joint above 150 N m. The robots are campaign samples 0..31 (common random
# numbers: every candidate meets the same ones).
#   biped tune scenarios/tune_smc.yaml --budget 200 --seed 1 --out out/tune_smc
#   biped run out/tune_smc/best.yaml
name: tune_smc
description: "classical SMC's gains tuned over paper_mc.yaml's uncertain robots"
campaign:
  seed: 1
tune:
  controller: smc
  robots: 32
  algorithm: pso
  budget: 200
  seed: 1
  parameters:
    smc.lambda1: {min: 10, max: 5000, scale: log}
    smc.lambda2: {min: 0.1, max: 500, scale: log}
    smc.k: {min: 1, max: 2000, scale: log}
    smc.phi: {min: 0.001, max: 1, scale: log}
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
  mode: continuous
  dt_s: 0.001
controllers:
  - name: smc
    kind: smc
    smc: {lambda1: 500, lambda2: 10, k: 200, phi: 0.1}
