# Monte Carlo of walking on a designed gait (docs/DESIGN.md): the robots, seed and
# uncertainty of scenarios/walk_mc.yaml (the same 200 sampled robots), the gait that
# `biped design scenarios/design_paper_knee_margin.yaml` writes (a Bezier HZD gait, impact
# invariant: no post-impact blend) and the controllers of the walk.yaml it writes.
# Side by side with walk_mc.yaml's hand-made phase gait (docs/DESIGN.md):
#   biped mc scenarios/walk_mc_designed_knee.yaml --threads 2 --out out/walk_mc_designed_knee
name: walk_mc_designed_knee
description: "walk_mc_designed.yaml on the gait of design_paper_knee_margin.yaml"
campaign:
  runs: 200
  seed: 1
uncertainty:
  base: paper
  mass_factor:
    - {uniform: [1.5, 2.5]}
    - {uniform: [1.5, 2.5]}
    - {uniform: [0.8, 1.2]}
    - {uniform: [1.5, 2.5]}
    - {uniform: [1.5, 2.5]}
  length_factor: {normal: {mean: 1.1, std: 0.03}}   # one factor for all five links (walk_mc.yaml says why)
  torso_mass_amplitude: {uniform: [0.0, 0.4]}
  disturbance:
    - {amplitude_Nm: {uniform: [0.2, 0.6]}, omega_radps: {uniform: [5, 15]}, phase_rad: 0}
    - {amplitude_Nm: {uniform: [0.05, 0.15]}, omega_radps: {uniform: [5, 15]}, phase_rad: 1.5707963267948966}
    - {amplitude_Nm: {uniform: [0.1, 0.3]}, omega_radps: {uniform: [5, 15]}, phase_rad: 0}
    - {amplitude_Nm: {uniform: [0.1, 0.3]}, omega_radps: {uniform: [5, 15]}, phase_rad: 1.5707963267948966}
    - {amplitude_Nm: {uniform: [0.15, 0.45]}, omega_radps: {uniform: [5, 15]}, phase_rad: 0}
gait:
  kind: bezier
  phase:
    c: [1.0, -0.47634069400630913, 0.0, 0.0, 0.0]
    theta_plus_rad: -0.2402656510187029
    theta_minus_rad: 0.23993239267671607
  coefficients:
    q1: [0.20099999001726687, 0.3179135450009448, -0.025893093365738334, 0.4813858443733983, -0.03814262255136424, 0.3302159584828906, 0.202458686236257]
    q2: [-0.4614756841894655, -0.408323935110662, -0.10885313497644591, -0.23579778762918746, -0.09699209672154177, -0.22852195587430968, 0.017958499656261433]
    q3: [-0.017958499656261433, -0.1382152981015885, -0.1525839186782663, -0.7252383391188075, 1.0828483427367919, 0.8566649307232829, 0.4614756841894655]
    q4: [0.202458686236257, 0.18155294070618036, 0.3830162976734057, -0.6106918478099027, 2.012070993104011, 0.9874059315320668, 0.20099999001726687]
initial:
  phase_rate_per_s: 2.7832732318854765
controllers:
  - name: ctc
    kind: ctc
    ctc: {kp: 2500, kd: 100, ki: 0}
  - name: smc
    kind: smc
    smc: {lambda1: 500, lambda2: 10, k: 200, phi: 0.1}
  - name: hybrid_smc
    kind: hybrid_smc
    smc: {lambda1: 500, lambda2: 10, k: 200, phi: 0.1, observer: true, compensator: true, lambda_c: 0.1, lambda_e: 0.001}
  - name: super_twisting
    kind: super_twisting
    super_twisting: {lambda1: 500, lambda2: 10, lipschitz: 500}
walk:
  steps: 20
  max_time_s: 30
  dt_s: 0.001
  mu: 0.7
