# Super-twisting at 1 kHz on the paper's plant (docs/RESULTS.md §5): the paper's
# classical SMC, the SMC with its boundary layer widened for sampling (Phi = 0.2,
# T k / Phi = 1), Levant's super-twisting (L = 500) and the generalized
# super-twisting of Moreno and Osorio (k3 = 20, L = 100), all sampled at 1 kHz.
#   biped run scenarios/super_twisting_sampled.yaml
name: super_twisting_sampled
description: "1 kHz sampled: classical SMC (Phi 0.1, 0.2), Levant's and the generalized super-twisting"
uncertainty: paper
sim: {mode: sampled, dt_s: 0.001}
controllers:
  - name: smc
    kind: smc
  - name: smc_phi_0.2
    kind: smc
    smc: {phi: 0.2}
  - name: super_twisting
    kind: super_twisting
  - name: gen_super_twisting
    kind: super_twisting
    super_twisting: {k3: 20, lipschitz: 100}
