# The fragility curve of walking on random terrain (docs/BENCHMARK.md, "Pushes and
# terrain"): scenarios/terrain_mc.yaml at six roughnesses (0 = flat). CTC, classical SMC and the
# hybrid WNN-SMC each walk 10 steps of the nominal robot's limit cycle
# (scenarios/walk.yaml's gait, no uncertainty) on ground whose every foothold has its
# own random height, N(0, sigma^2); the 100 terrains are the same at every sigma (a
# sweep's common random numbers: terrain k is sigma times the same draws), so each
# value is terrain_mc.yaml with that sigma, sample for sample. A sample succeeds for a
# controller when it walks every step with the stance contact valid throughout; the
# margin is the largest sigma with >= 95 % success.
#   biped mc scenarios/terrain_sweep.yaml --threads 2
name: terrain_sweep
description: "10 steps on random terrain, foothold heights N(0, sigma^2) for sigma 0..15 mm, three controllers, 100 terrains"
campaign:
  runs: 100
  seed: 1
  sweep: {key: environment.terrain.height_std_m, values: [0, 0.0025, 0.005, 0.0075, 0.01, 0.015]}
uncertainty: none
gait:
  kind: phase
  step_length_m: 0.30
  hip_height_m: 0.58
  clearance_m: 0.08
  torso_angle_rad: -0.07
initial:
  phase_rate_per_s: 2.5
controllers:
  - name: ctc
    kind: ctc
    ctc: {kp: 1000, kd: 500}
  - name: smc
    kind: smc
    smc: {lambda1: 500, lambda2: 10, k: 200, phi: 0.1}
  - name: hybrid_smc
    kind: hybrid_smc
    smc: {lambda1: 500, lambda2: 10, k: 200, phi: 0.1, lambda_c: 0.1, lambda_e: 0.001}
walk:
  steps: 10
  max_time_s: 20
  dt_s: 0.001
  mu: 0.7
  post_impact_blend_tau: 0.4
environment:
  terrain: {height_std_m: 0.01, seed: 1}
