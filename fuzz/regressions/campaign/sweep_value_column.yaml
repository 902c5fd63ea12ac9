# Fragility under motor bandwidth (docs/BENCHMARK.md, "Sensing: fragility
# curves"): as scenarios/sensing_sweep.yaml, exact sensing, every joint's motor a
# first-order lag T dtau/dt = u - tau (docs/MODEL.md §7, "Sensing and
# actuation") with T from 0 (ideal) to 2 ms (cut-off 80 Hz).
#   biped mc scenarios/actuation_sweep.yaml --threads 2
name: actuation_sweep
description: "every controller against the motors' time constant, 4 kHz sampled, 100 robots"
campaign:
  runs: 100
  seed: 1
  sweep: {key: actuation.time_constant_s, values: [0, 0.0001, 0.00025, 0.0005, 0.001, 0.002]}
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
