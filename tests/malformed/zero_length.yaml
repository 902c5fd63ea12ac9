# expect: model.links[1].length_m: must be > 0, got 0
name: zero_length
model:
  links:
    - {}
    - {length_m: 0, com_m: 0}
    - {}
    - {}
    - {}
