# Walking Monte Carlo on random terrain (docs/BENCHMARK.md, "Pushes and terrain"):
# CTC, classical SMC and the hybrid WNN-SMC each walk 10 steps of the nominal
# robot's limit cycle (scenarios/walk.yaml's gait, no uncertainty) on ground whose
# every foothold has its own random height, N(0, (1 cm)^2), drawn per sample from the
# sample's seeded stream (docs/MODEL.md §7, "Environment"). The robots differ in
# their terrain alone. A sample succeeds for a controller when it walks every step
# with the stance contact valid throughout.
#   biped mc scenarios/terrain_mc.yaml --threads 2
# Other roughness: --set is not a campaign flag, so edit environment.terrain.height_std_m.
name: terrain_mc
description: "10 steps on random terrain (foothold heights N(0, (1 cm)^2)), three controllers, 100 terrains"
campaign:
  runs: 100
  seed: 1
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
