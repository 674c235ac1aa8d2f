# The valid starting point of the bad-input catalogue's afc-tune cases (tests/bad_input): a
# 0.05-second, two-evaluation, 8-rule version of tests/data/quick_tune.yaml. `afc tune` accepts it;
# each tune_* case in ../cases/ changes one thing (see ../catalogue.json).
format: afc-tune
version: 1
name: bad_input_base

plant:
  type: inverted_pendulum
  cart_mass: 1.0
  pole_mass: 0.1
  half_length: 0.5
  gravity: 9.8

scenario:
  duration: 0.05
  plant_step: 1.0e-4
  initial_state: [0.10471975511965977, 0.0]
  reference: {shape: sine, amp