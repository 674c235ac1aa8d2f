# afc-tune config for scheme mimo_regularised_fuzzy (afc design --print-defaults --scheme mimo_regularised_fuzzy;
# docs/config.md). The controller holds the parameters of
# seed 004, examples::seed004_params(150)
# (the start of the seed004_two_link_robot target).
# Its keys are those of a frozen file's controller object, less what afc computes.
format: afc-tune
version: 1
name: mimo_regularised_fuzzy_defaults

# Seed 004's two-link arm (built in; preset seed004, x = [q1, q1', q2, q2']).
plant:
  type: planar_arm
  preset: seed004

# The closed-loop simulation every candidate is priced on (docs/config.md).
scenario:
  duration: 1.0
  plant_step: 1.0e-4
  initial_state: [0.5, 0.0, 0.25, 0.0]
  references:
    - {shape: sine, amplitude: 1.0, angular_frequency: 1.0}
    - {shape: sine, amplitude: 1.0, angular_frequency: 1.0}
  transient: 1.0

controller:
  # The scheme (required).
  scheme: mimo_regularised_fuzzy
  # Controller period [s], a multiple of scenario.plant_step (required).
  sample_time: 0.0001
  # Initial bound estimate of the robust term (>= 0).
  delta0: 0.0
  # Regularisation of the inverse of G_hat (> 0).
  eps0: 0.001
  # Bounds of f's approximation error, one per output (>= 0).
  epsbar_f: [0.2,0.2]
  # Bounds of g's approximation error, p x p (>= 0).
  epsbar_g: [[0.2,0.2],[0.2,0.2]]
  # Learning rate of the robust term (>= 0).
  eta_0: 0.2
  # Learning rate of theta_f (>= 0).
  eta_f: 0.5
  # Learning rate of theta_g (>= 0).
  eta_g: 0.5
  # ||s||^2 below which the robust term is 0 (> 0).
  guard: 1e-12
  # u_M of the tanh input bound (omit for none).
  input_bound: 150.0
  # Reaching-law gains s' = -K_0 s, one per output, > 0.
  k0: [15.0,15.0]
  # Sliding-surface slopes s_i = e_i' + lambda_i e_i, one per output, > 0.
  lambda: [25.0,25.0]
  # The Gaussian sets: form unit_exponent exp(-((x - c) / w)^2) or half_exponent
  # exp(-((x - c) / w)^2 / 2); one {centres, widths, shoulders} per input (required).
  memberships: {"form":"half_exponent","inputs":[{"centres":[-1.25,0.0,1.25],"widths":[0.6,0.6,0.6]},{"centres":[-1.25,0.0,1.25],"widths":[0.6,0.6,0.6]},{"centres":[-1.25,0.0,1.25],"widths":[0.6,0.6,0.6]},{"centres":[-1.25,0.0,1.25],"widths":[0.6,0.6,0.6]}]}
  # Initial consequents of f: one number (every entry), one row (every rule) or the full
  # matrix (one row per rule).
  theta_f0: [0.0, 0.0, 0.0]
  # Initial consequents of g (row: theta_g11, theta_g12, ..., one column per (i, j)): one
  # number, one row (every rule) or the full matrix.
  theta_g0: [1.0,0.0,0.0,1.0]

# The search: one stage over path tunables of the controller section (any numeric
# field, e.g. controller.lambda[0]). algorithm: a derivative-free NLopt algorithm
# (LN_*, GN_*; afc list), ipopt_fd (Ipopt, central-difference gradients) or ceres_lm
# (Levenberg-Marquardt on the nominal run's tracking errors; no scenarios).
tuning:
  algorithm: LN_BOBYQA
  max_evaluations: 30
  # The cost: ise_weight ISE + effort_weight mean u^2, plus penalties (docs/config.md).
  cost: {ise_weight: 1.0, effort_weight: 0.0}
  parameters:
    - {name: "controller.lambda[0]", min: 5.0, max: 60.0, scale: log}
    - {name: "controller.lambda[1]", min: 5.0, max: 60.0, scale: log}
    - {name: controller.eta_f, min: 0.05, max: 5.0, scale: log}
