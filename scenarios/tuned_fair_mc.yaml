# The fair tuned comparison (docs/TUNING.md): the seed-1 gains of scripts/fair_tuning.sh for CTC with
# integral action, classical SMC, the hybrid WNN-SMC and super-twisting, each tuned on the robots
# 0..31 of campaign seed 1 at 1 kHz, rerun together on 1000 robots none was tuned on (seed 2).
#   biped mc scenarios/tuned_fair_mc.yaml --out out/tuned_fair_mc
name: tuned_fair_mc
description: "the four controllers tuned on the same 32 robots at 1 kHz, on 1000 new ones"
campaign:
  seed: 2
  runs: 1000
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
sim:
  mode: sampled
  dt_s: 0.001
controllers:
  - name: "ctc"
    kind: ctc
    ctc:
      kp: 2633587.8491688147
      kd: 2183.2693492545422
      ki: 4.018336118909838
  - name: "smc"
    kind: smc
    smc:
      lambda1: 1063.630827386839
      lambda2: 0.10520065932261216
      k: 1177.0139157112574
      phi: 0.9435258081727652
  - name: "hybrid_smc"
    kind: hybrid_smc
    smc:
      lambda1: 1154.1747705123398
      lambda2: 1.1873006473378986
      k: 1051.1931369550473
      phi: 1
      observer: true
      compensator: true
      lambda_c: 582.1510375251548
      lambda_e: 0.001
      sigma: 0
      dead_zone: 0
      wnn:
        inputs: [e, de, qd, dqd, ddqd]
        input_scale: [0.01, 0.1, 0.5, 3, 30]
        nodes: 4
        centre_min: -1
        centre_max: 1
        dilation_min: 0.5
        dilation_max: 1.5
        seed: 1
        grid_inputs: []
  - name: "super_twisting"
    kind: super_twisting
    super_twisting:
      lambda1: 1895.1108508989992
      lambda2: 0.6129526606025834
      lipschitz: 7.591199796472672
      k1: 0
      k2: 0
      k3: 46.79756801237442
