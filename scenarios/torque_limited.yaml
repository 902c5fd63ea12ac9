# Actuators limited to 60 N m (hips) and 40 N m (knees); the contact is checked
# with a lower friction coefficient and the run stops if the foot would slip.
name: torque_limited
description: "paper's experiment with actuator limits and mu = 0.5"
model:
  links:
    torso: {mass_kg: 14.79}
sim:
  torque_limit: [40, 60, 60, 40]
  contact: {mu: 0.5}
controllers:
  - {name: ctc, kind: ctc}
  - name: hybrid_smc
    kind: hybrid_smc
