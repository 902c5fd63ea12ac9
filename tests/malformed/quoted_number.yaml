# expect: sim.dt_s: must be a number, got string '0.001' (remove the quotes)
name: quoted_number
sim:
  dt_s: "0.001"
