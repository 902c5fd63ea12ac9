# Fragility under sensor delay (docs/BENCHMARK.md, "Sensing: fragility curves"):
# every registered kind, CTC also at the SMC's boundary-layer gains (the PID it
# equals inside the layer, docs/RESULTS.md §4), on 100 robots of paper_mc.yaml's
# uncertainty (the same robots at every value), 4 kHz sampled (T Kd = 0.625 for the
# matched CTC: its sampled loop is stable, scenarios/sampling_sweep.yaml), the
# measured q and dq delayed by 0 .. 2 ms.
#   biped mc scenarios/sensing_sweep.yaml --threads 2
name: sensing_sweep
description: "every controller against a pure sensor delay, 4 kHz sampled, 100 robots"
campaign:
  runs: 100
  seed: 1
  sweep: {key: sensing.delay_s, values: [0, 0.00025, 0.0005, 0.001, 0.0015, 0.002]}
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
controllers:
  - {name: ctc, kind: ctc}
  - {name: ctc_matched, kind: ctc, ctc: {kp: 1000010, kd: 2500, ki: 20000}}
  - {name: smc, kind: smc}
  - {name: hybrid_smc, kind: hybrid_smc}
  - {name: super_twisting, kind: super_twisting}
  - {name: adaptive_smc, kind: adaptive_smc}
