# Where the matched CTC stops equalling the SMC (docs/BENCHMARK.md, "Sensing:
# fragility curves"): the sample time of the zero-order-hold loop from 0.1 ms to
# 1 ms (T Kd = 0.25 .. 2.5 for Kd = 2500), each a whole divisor of the 0.6 s step
# (0.6 s / 700, / 650, / 630 near 1 ms), exact sensing, every registered kind, 100
# robots of paper_mc.yaml's uncertainty.
#   biped mc scenarios/sampling_sweep.yaml --threads 2
name: sampling_sweep
description: "every controller against the sample time of the held-torque loop, 100 robots"
campaign:
  runs: 100
  seed: 1
  sweep: {key: sim.dt_s, values: [0.0001, 0.00025, 0.0005, 0.00075, 0.0008, 0.000857142857143, 0.000923076923077, 0.000952380952381, 0.001]}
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
sim: {mode: sampled}
controllers:
  - {name: ctc, kind: ctc}
  - {name: ctc_matched, kind: ctc, ctc: {kp: 1000010, kd: 2500, ki: 20000}}
  - {name: smc, kind: smc}
  - {name: hybrid_smc, kind: hybrid_smc}
  - {name: super_twisting, kind: super_twisting}
  - {name: adaptive_smc, kind: adaptive_smc}
