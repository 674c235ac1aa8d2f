# A plant that is not built into afc, written as equations: the forced Duffing oscillator
#   x'' = -delta x' - alpha x - beta x^3 + gamma cos(w t) + u,
# chaotic without control for these constants (alpha = -1, beta = 1: a double well; gamma = 0.5,
# w = 1.2). In companion form x1 = x, x2 = x', x2' = f(x, t) + g(x) u. The seed-000 controller
# (gp_robust_fnn) makes x track r = 0.5 sin t while afc tunes five of its design choices.
# Run: afc tune examples/custom_plant_equations/tune.yaml --out out/duffing   (a few seconds)
format: afc-tune
version: 1
name: duffing_oscillator

plant:
  type: equations
  order: 2
  states: [x, v]                       # x1 = position, x2 = velocity
  constants: {delta: 0.3, alpha: -1.0, beta: 1.0, gamma: 0.5, w: 1.2}
  f: "-delta*v - alpha*x - beta*x^3 + gamma*cos(w*t)"
  g: "1"

scenario:
  duration: 5.0
  plant_step: 1.0e-3
  initial_state: [1.0, 0.0]            # in the right-hand well
  reference: {shape: sine, amplitude: 0.5, angular_frequency: 1.0}
  transient: 2.0
  divergence_bound: 50.0

controller:
  scheme: gp_robust_fnn
  sample_time: 1.0e-3
  error_dynamics: {pole_rate: 2.0}
  lyapunov_q: [[10.0, 0.0], [0.0, 10.0]]
  memberships:
    form: unit_exponent
    inputs:
      - {min: -1.5, max: 1.5, sets: 5}   # x_01
      - {min: -1.5, max: 1.5, sets: 5}   # x_02
      - {min: -20.0, max: 20.0, sets: 5} # u_0
  initial_consequents: {seed: 7, range: [-1.0, 1.0], gain_range: [0.8, 1.2]}
  adaptation:
    law: generalized_projection
    learning_rate: 10.0
    zeta: 2.0
    radii: [30.0, 30.0, 30.0, 15.0]
    clip_to_outer_radius: true
  robust: {switching_gain: 5.0, boundary_layer: 0.05}
  b_hat: {floor: 0.05, projection: false}
  nominal_point: {policy: affine}

tuning:
  algorithm: LN_BOBYQA
  max_evaluations: 30
  seed: 1
  cost: {ise_weight: 1.0e3, effort_weight: 1.0e-2, max_abs_u: 50.0, max_gain_floor_fraction: 0.01}
  parameters:
    - {name: pole_rate, min: 0.5, max: 10.0, scale: log}
    - {name: switching_gain, min: 0.5, max: 40.0, scale: log}
    - {name: learning_rate, min: 1.0, max: 200.0, scale: log}
    - {name: boundary_layer, min: 0.0, max: 0.5}
    - {name: lyapunov_q11, min: 1.0, max: 1000.0, scale: log}
