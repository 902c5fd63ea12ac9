# expect: gait.period_s: must be a number, got 'fast'
name: non_numeric
gait:
  period_s: fast
