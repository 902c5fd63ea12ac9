# expect: syntax_error.yaml:6:1: YAML syntax error
name: syntax_error
sim:
  dt_s: 0.001
  mode: [continuous
