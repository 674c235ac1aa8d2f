# Seed 000, Example 2, tuned for the worst of three plants (masses x0.8, x1, x1.2): the inverted pendulum (M = 1 kg, m = 0.1 kg, l = 0.5 m) tracking
# r = (pi/30) sin t under the disturbance 0.3 sin(10 t). The controller section holds the paper's
# own values (gamma = 10, kappa = (1, 2) i.e. a double pole at -1, Q = diag(10, 10),
# m_theta = 30 / 15, y_f = 20, theta(0) uniform in [-2, 2] and b_hat(0) in [0.8, 1]); afc's
# resolutions of what the paper leaves open are documented in docs/seed-000.md.
format: afc-tune
version: 1
name: seed000_pendulum_robust

plant:
  type: inverted_pendulum
  cart_mass: 1.0
  pole_mass: 0.1
  half_length: 0.5
  gravity: 9.8

scenario:
  duration: 10.0
  plant_step: 1.0e-4
  initial_state: [0.10471975511965977, 0.0]   # [pi/30, 0]
  reference: {shape: sine, amplitude: 0.10471975511965977, angular_frequency: 1.0}
  disturbance: {shape: sine, amplitude: 0.3, angular_frequency: 10.0}
  transient: 2.0
  divergence_bound: 100.0

controller:
  scheme: gp_robust_fnn
  sample_time: 1.0e-4
  error_dynamics: {pole_rate: 1.0}             # kappa = (1, 2)
  lyapunov_q: [[10.0, 0.0], [0.0, 10.0]]
  memberships:                                 # 5 Gaussians per input, width = spacing
    form: unit_exponent
    inputs:
      - {min: -0.5235987755982988, max: 0.5235987755982988, sets: 5}   # x_01 on [-m_x, m_x]
      - {min: -0.5235987755982988, max: 0.5235987755982988, sets: 5}   # x_02
      - {min: -50.0, max: 50.0, sets: 5}                               # u_0 on [-m_u, m_u]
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
  max_evaluations: 60
  seed: 1
  cost: {ise_weight: 1.0e4, effort_weight: 1.0e-3, max_gain_floor_fraction: 0.01}   # b_hat off its floor
  parameters:
    - {name: pole_rate, min: 0.5, max: 10.0, scale: log}
    - {name: switching_gain, min: 0.5, max: 40.0, scale: log}
    - {name: learning_rate, min: 1.0, max: 200.0, scale: log}
    - {name: boundary_layer, min: 0.0, max: 0.5}
    - {name: lyapunov_q11, min: 1.0, max: 1000.0, scale: log}
  scenarios:                                   # priced on the nominal plant and two variations
    mass_scales: [0.8, 1.2]                    # cart and pole masses scaled together
    aggregate: worst                           # or mean, or cvar (with cvar_alpha)
    threads: 2                                 # the result does not depend on this
