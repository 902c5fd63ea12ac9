# Monte Carlo of walking on a designed gait (docs/DESIGN.md): the robots, seed and
# uncertainty of scenarios/walk_mc.yaml (the same 200 sampled robots), the gait that
# `biped design scenarios/design_paper.yaml` writes (a Bezier HZD gait, impact
# invariant: no post-impact blend) and the controllers of the walk.yaml it writes.
# Side by side with walk_mc.yaml's hand-made phase gait (docs/DESIGN.md):
#   biped mc scenarios/walk_mc_designed.yaml --threads 2 --out out/walk_mc_designed
name: walk_mc_designed
description: "20 steps under the paper's uncertainty on the gait biped design makes of scenarios/design_paper.yaml, every controller of its walk.yaml"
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
    c: [1, -0.47634069400630913, 0, 0, 0]
    theta_plus_rad: -0.24092192095118437
    theta_minus_rad: 0.2373219210050277
  coefficients:
    q1: [0.07224420207260476, 0.29621550133855457, -0.39476355719165324, 0.5559248130158017, -0.3412244766684517, 0.2257449566561294, 0.11065402220777694]
    q2: [-0.3851230717732607, -0.4088621968188606, 0.12347968779590196, -0.2526363317439254, 0.15182950399856104, -0.15053415269149772, 0.07300711042762464]
    q3: [-0.07300711042762464, -0.15839590035426543, -0.4194294502426172, -0.6672962981739952, 0.5837140714920221, 0.6207434588724521, 0.3851230717732607]
    q4: [0.11065402220777694, 0.11922934309064247, -0.18820466231017804, 0.05832403148190815, 1.129495263852639, 0.4870454306991146, 0.07224420207260476]
initial:
  phase_rate_per_s: 2.216157457275849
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
