# Fragility of walking under sensor delay (docs/BENCHMARK.md, "Walking under sensor
# delay"): CTC at the paper's gains, CTC at the SMC's boundary-layer gains (the PID
# it equals inside the layer, docs/RESULTS.md §4), the classical SMC and the hybrid
# WNN-SMC each walk 10 steps of scenarios/walk_mc.yaml's gait on 100 robots of its
# uncertainty (the same robots at every value), the controller sampled at 4 kHz
# (walk.mode: sampled, one clock across the touchdowns), the measured q and dq
# delayed by 0 .. 4 ms. The touchdown is sensed with the same delay: the
# controller tracks the last step until its sensors report the impact
# (docs/WALKING.md, "Sampled control and sensing"). A sample succeeds for a
# controller when it walks every step with the stance contact valid throughout.
#   biped mc scenarios/walk_sensing_sweep.yaml --threads 2
name: walk_sensing_sweep
description: "walking against a pure sensor delay, 4 kHz sampled, 100 robots, 10 steps"
campaign:
  runs: 100
  seed: 1
  sweep: {key: sensing.delay_s, values: [0, 0.00025, 0.0005, 0.001, 0.002, 0.004]}
uncertainty:
  base: paper
  mass_factor:
    - {uniform: [1.5, 2.5]}
    - {uniform: [1.5, 2.5]}
    - {uniform: [0.8, 1.2]}
    - {uniform: [1.5, 2.5]}
    - {uniform: [1.5, 2.5]}
  length_factor: {normal: {mean: 1.1, std: 0.03}}
  torso_mass_amplitude: {uniform: [0.0, 0.4]}
  disturbance:
    - {amplitude_Nm: {uniform: [0.2, 0.6]}, omega_radps: {uniform: [5, 15]}, phase_rad: 0}
    - {amplitude_Nm: {uniform: [0.05, 0.15]}, omega_radps: {uniform: [5, 15]}, phase_rad: 1.5707963267948966}
    - {amplitude_Nm: {uniform: [0.1, 0.3]}, omega_radps: {uniform: [5, 15]}, phase_rad: 0}
    - {amplitude_Nm: {uniform: [0.1, 0.3]}, omega_radps: {uniform: [5, 15]}, phase_rad: 1.5707963267948966}
    - {amplitude_Nm: {uniform: [0.15, 0.45]}, omega_radps: {uniform: [5, 15]}, phase_rad: 0}
gait:
  kind: phase
  step_length_m: 0.30
  hip_height_m: 0.60
  clearance_m: 0.04
  torso_angle_rad: -0.07
initial:
  phase_rate_per_s: 2.5
controllers:
  - name: ctc
    kind: ctc
    ctc: {kp: 1000, kd: 500}
  - name: ctc_matched
    kind: ctc
    ctc: {kp: 1000010, kd: 2500, ki: 20000}
  - name: smc
    kind: smc
    smc: {lambda1: 500, lambda2: 10, k: 200, phi: 0.1}
  - name: hybrid_smc
    kind: hybrid_smc
    smc: {lambda1: 500, lambda2: 10, k: 200, phi: 0.1, lambda_c: 0.1, lambda_e: 0.001, wnn: {nodes: 4, seed: 1}}
walk:
  mode: sampled
  dt_s: 0.00025
  steps: 10
  max_time_s: 15
  mu: 0.7
  post_impact_blend_tau: 0.4
