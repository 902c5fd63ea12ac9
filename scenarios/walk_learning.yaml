# Learning while walking: classical SMC and the phase-indexed learning hybrid SMC
# walk 60 steps under the paper's uncertainty, with impacts and one continuous
# clock (the disturbance, the torso-mass law, the WNN weights and E_hat run on
# from step to step; only the integral of e is reset at each impact,
# walk.reset_integral_at_impact's default).
name: walk_learning
description: "learning while walking: classical SMC vs the phase-indexed learning hybrid SMC, 60 steps, paper uncertainty"
uncertainty: paper
gait:
  kind: phase
  step_length_m: 0.30
  hip_height_m: 0.60
  clearance_m: 0.04
  torso_angle_rad: -0.07
initial:
  phase_rate_per_s: 2.5
controllers:
  - name: smc
    kind: smc
  - name: learning_hybrid
    kind: hybrid_smc
    smc:
      lambda_c: 1e6
      wnn:
        inputs: [phase]
        input_scale: [1]
        nodes: 32
        grid_inputs: [0]
        centre_min: -1.2
        centre_max: 1.2
        dilation_min: 0.12
        dilation_max: 0.12
walk:
  steps: 60
  max_time_s: 80
  dt_s: 0.001
  mu: 0.7
  post_impact_blend_tau: 0.4
