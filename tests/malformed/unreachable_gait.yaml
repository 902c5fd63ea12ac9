# expect: gait: the stance leg cannot reach
# expect: gait.hip_height_m (= 0.9)
name: unreachable_gait
gait:
  hip_height_m: 0.9
