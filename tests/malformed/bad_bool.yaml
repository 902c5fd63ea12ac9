# expect: sim.stop_on_contact_violation: must be true or false, got 'yes'
name: bad_bool
sim:
  stop_on_contact_violation: yes
