# Fragility under a push (docs/BENCHMARK.md, "Pushes and terrain"): every
# registered kind, CTC also at the SMC's boundary-layer gains, on 100 robots of
# paper_mc.yaml's uncertainty (the same robots at every value), 4 kHz sampled as
# the sensing sweeps, and a forward push of 0.05 s on the true torso's centre of
# mass at mid-step (t = 0.3 s), its magnitude swept (docs/MODEL.md §7, "Environment").
#   biped mc scenarios/push_sweep.yaml --threads 2
name: push_sweep
description: "every controller against a forward push on the torso at mid-step, 4 kHz sampled, 100 robots"
campaign:
  runs: 100
  seed: 1
  sweep: {key: "environment.pushes[0].magnitude_N", values: [0, 100, 200, 300, 350, 400, 450, 500, 550, 600, 700, 800]}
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
environment:
  pushes:
    - {magnitude_N: 0, angle_rad: 0, start_s: 0.3, duration_s: 0.05}
controllers:
  - {name: ctc, kind: ctc}
  - {name: ctc_matched, kind: ctc, ctc: {kp: 1000010, kd: 2500, ki: 20000}}
  - {name: smc, kind: smc}
  - {name: hybrid_smc, kind: hybrid_smc}
  - {name: super_twisting, kind: super_twisting}
  - {name: adaptive_smc, kind: adaptive_smc}
