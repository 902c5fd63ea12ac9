# Fragility under encoder quantisation (docs/BENCHMARK.md, "Sensing: fragility
# curves"): as scenarios/sensing_sweep.yaml, no delay, every joint's encoder at
# 2^24 .. 2^14 counts per revolution (listed from the finest: the margin
# walks them in that order), dq differenced from the quantised q through
# a 200 Hz first-order low-pass (docs/MODEL.md §7, "Sensing and actuation").
#   biped mc scenarios/sensing_sweep_quantisation.yaml --threads 2
name: sensing_sweep_quantisation
description: "every controller against encoder quantisation (dq differenced, 200 Hz low-pass), 4 kHz sampled, 100 robots"
campaign:
  runs: 100
  seed: 1
  sweep: {key: sensing.counts_per_rev, values: [16777216, 4194304, 1048576, 524288, 262144, 65536, 16384]}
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
