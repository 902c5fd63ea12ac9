# expect: gait.step_lenght_m: unknown key (did you mean 'step_length_m'?)
name: unknown_key
gait:
  step_lenght_m: 0.3
