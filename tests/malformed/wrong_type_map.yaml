# expect: sim: must be a map, got '0.001'
name: wrong_type_map
sim: 0.001
