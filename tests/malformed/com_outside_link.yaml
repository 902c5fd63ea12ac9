# expect: model.links.swing_shank.com_m: must lie in [0, length_m = 0.332], got 0.5
name: com_outside_link
model:
  links:
    swing_shank: {com_m: 0.5}
