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
  reference: {shape: sine, amplitude: 0.10471975511965977, angular_frequency: 1.0}
  disturbance: {shape: sine, amplitude: 0.3, angular_frequency: 10.0}
  transient: 0.01
  divergence_bound: 100.0

controller:
  scheme: gp_robust_fnn
  sample_time: 1.0e-4
  error_dynamics: {pole_rate: 1.0}
  lyapunov_q: [[10.0, 0.0], [0.0, 10.0]]
  memberships:
    form: unit_exponent
    inputs:
      - {min: -0.5235987755982988, max: 0.5235987755982988, sets: 2}
      - {min: -0.5235987755982988, max: 0.5235987755982988, sets: 2}
      - {min: -50.0, max: 50.0, sets: 2}
  initial_consequents: {seed: 2001, range: [-2.0, 2.0], gain_range: [0.8, 1.0]}
  adaptation:
    law: generalized_projection
    learning_rate: 10.0
    zeta: 2.0
    radii: [30.0, 30.0, 30.0, 15.0]
    clip_to_outer_radius: true
  robust: {switching_gain: 20.0, boundary_layer: 0.0}
  b_hat: {floor: 0.05, projection: false}
  nominal_point: {policy: affine}

tuning:
  algorithm: LN_BOBYQA
  max_evaluations: 2
  seed: 1
  cost: {ise_weight: 1.0e4, effort_weight: 1.0e-3}
  parameters:
    - {name: pole_rate, min: 0.5, max: 10.0, scale: log}
    - {name: learning_rate, min: 1.0, max: 200.0, scale: log}
  scenarios:
    cases:
      - {name: heavy, plant: {m1: 2.0}}
