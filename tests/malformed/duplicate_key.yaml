# expect: gait.period_s: duplicate key
name: duplicate_key
gait:
  period_s: 0.6
  period_s: 0.7
