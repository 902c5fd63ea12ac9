# Fragility under sensor delay at three encoder resolutions, a grid sweep
# (docs/BENCHMARK.md, "Delay and encoder together"): as
# scenarios/sensing_sweep_quantisation.yaml (every registered kind and the
# matched CTC, 100 robots, 4 kHz sampled, dq differenced from the quantised q
# through a 200 Hz low-pass), the measured signals delayed by 0 .. 2 ms at
# 2^24, 2^20 and 2^16 counts per revolution: 15 cells, the same robots in each.
#   biped mc scenarios/sensing_grid.yaml --threads 2
name: sensing_grid
description: "every controller against sensor delay at three encoder resolutions (dq differenced, 200 Hz), 4 kHz sampled, 100 robots"
campaign:
  runs: 100
  seed: 1
  sweep:
    key: sensing.delay_s
    values: [0, 0.00025, 0.0005, 0.001, 0.002]
    grid: {key: sensing.counts_per_rev, values: [16777216, 1048576, 65536]}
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
sim: {mode: sampled, dt_s: 0.00025}
sensing: {dq_source: difference, dq_cutoff_hz: 200}
controllers:
  - {name: ctc, kind: ctc}
  - {name: ctc_matched, kind: ctc, ctc: {kp: 1000010, kd: 2500, ki: 20000}}
  - {name: smc, kind: smc}
  - {name: hybrid_smc, kind: hybrid_smc}
  - {name: super_twisting, kind: super_twisting}
  - {name: adaptive_smc, kind: adaptive_smc}
