# docs/RESULTS.md §2f, with error control: classical SMC with a thin boundary
# layer (Phi = 1e-4: the layer's gain k/Phi = 2e6 1/s) on the paper's
# uncertain plant, integrated by CVODE's BDF (sim.integrator: cvode_bdf).
# RK4 reaches Table 2's 1e-7 rad here only at h = 1 us (600 000 steps, h k/Phi
# <= 2 for stability); the BDF is not bound by that stability limit and takes
# ~1 150 steps of its own, sampled on the 1 ms grid (the recorded rows, the
# metrics and the contact checks).
#   biped run scenarios/smc_phi_1e-4_adaptive.yaml
name: smc_phi_1e-4_adaptive
description: "classical SMC, Phi = 1e-4, paper's uncertainty; CVODE BDF, rtol 1e-10, output every 1 ms"
uncertainty:
  mass_factor: [2, 2, 1, 2, 2]          # m1, m2, m4, m5 doubled
  length_factor: [1.1, 1.1, 1.1, 1.1, 1.1]
  torso_mass_amplitude: 0.2             # torso mass +-20% over one step period
  disturbance:                          # tau_d = [0.4 sin 10t, 0.1 cos 10t, 0.2 sin 10t, 0.2 cos 10t, 0.3 sin 10t]
    - {amplitude_Nm: 0.4, omega_radps: 10, phase_rad: 0}
    - {amplitude_Nm: 0.1, omega_radps: 10, phase_rad: 1.5707963267948966}
    - {amplitude_Nm: 0.2, omega_radps: 10, phase_rad: 0}
    - {amplitude_Nm: 0.2, omega_radps: 10, phase_rad: 1.5707963267948966}
    - {amplitude_Nm: 0.3, omega_radps: 10, phase_rad: 0}
sim:
  mode: continuous
  integrator: cvode_bdf
  dt_s: 0.001       # the output grid: samples, metrics and contact checks at t_k = k dt_s
  rtol: 1.0e-10
  atol: 1.0e-12     # rad, rad/s and the controller state's units
  max_steps: 1000000
controllers:
  - name: smc
    kind: smc
    smc: {lambda1: 500, lambda2: 10, k: 200, phi: 1.0e-4}
