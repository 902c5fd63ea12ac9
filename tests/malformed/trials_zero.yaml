# expect: trials: must lie in 1..100000, got 0
name: trials_zero
trials: 0
