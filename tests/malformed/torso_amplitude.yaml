# expect: uncertainty.torso_mass_amplitude: must lie in (-1, 1) so the mass stays positive, got 1.5
name: torso_amplitude
uncertainty:
  torso_mass_amplitude: 1.5
