# afc-tune config for scheme observer_it2_fnn (afc design --print-defaults --scheme observer_it2_fnn;
# docs/config.md). The controller holds the parameters of
# seed 001 Example 2, examples::seed001_example2_params()
# (the start of the seed001_two_link_robot target).
# Its keys are those of a frozen file's controller object, less what afc computes.
format: afc-tune
version: 1
name: observer_it2_fnn_defaults

# Seed 001 Example 2's two-link arm (built in; preset seed001: l_ce = 0.6).
plant:
  type: planar_arm
  preset: seed001

# The closed-loop simulation every candidate is priced on (docs/config.md).
scenario:
  duration: 2.0
  plant_step: 1.0e-3
  initial_state: [0.0, 0.0, 0.0, 0.0]
  references:
    - {shape: sine, amplitude: 1.0, angular_frequency: 1.0}
    - {shape: sine, amplitude: 1.0, angular_frequency: 1.0}
  transient: 1.0

controller:
  # The scheme (required).
  scheme: observer_it2_fnn
  # Controller period [s], a multiple of scenario.plant_step (required).
  sample_time: 0.001
  # Q_c and Q_o of A_c^T P_c + P_c A_c + Q_c = 0 and A_o^T P_o + P_o A_o + Q_o = 0: a
  # number q (q I) or an n x n matrix each. afc solves Pc and Po from kc, ko and these
  # (writing Pc or Po here is an error); the certificate records Q_c and Q_o.
  lyapunov_q: {controller: 1.0, observer: 1.0}
  Pc: [[1.0, 0.0], [0.0, 1.0]]
  # Largest value of the bound estimates (>= 0).
  bound_cap: 10.0
  # One per subsystem: the ST2FNNs of f and g (pair sets {centre_p, centre_q, narrow,
  # wide}, inputs indexing z = [x_hat (p n), u_prev (p)], theta = [w_r, w_l, q_r, q_l] or
  # one number w for w everywhere with q = 1/2); g_sets [] with known_g when g is known.
  channels: [{"f_inputs":[0,1,2,3,5],"f_sets":[{"centre_p":[-1.0,0.0,1.0],"centre_q":[-1.0,0.0,1.0],"narrow":[0.4,0.4,0.4],"wide":[0.8,0.8,0.8]},{"centre_p":[-1.0,0.0,1.0],"centre_q":[-1.0,0.0,1.0],"narrow":[0.4,0.4,0.4],"wide":[0.8,0.8,0.8]},{"centre_p":[-20.0,0.0,20.0],"centre_q":[],"narrow":[8.49,8.49,8.49],"wide":[8.49,8.49,8.49]}],"g_inputs":[0,1,2,3],"g_sets":[{"centre_p":[-1.0,0.0,1.0],"centre_q":[-1.0,0.0,1.0],"narrow":[0.4,0.4,0.4],"wide":[0.8,0.8,0.8]},{"centre_p":[-1.0,0.0,1.0],"centre_q":[-1.0,0.0,1.0],"narrow":[0.4,0.4,0.4],"wide":[0.8,0.8,0.8]}],"known_g":1.0,"theta_f0":0.0,"theta_g0":0.795799},{"f_inputs":[0,1,2,3,4],"f_sets":[{"centre_p":[-1.0,0.0,1.0],"centre_q":[-1.0,0.0,1.0],"narrow":[0.4,0.4,0.4],"wide":[0.8,0.8,0.8]},{"centre_p":[-1.0,0.0,1.0],"centre_q":[-1.0,0.0,1.0],"narrow":[0.4,0.4,0.4],"wide":[0.8,0.8,0.8]},{"centre_p":[-20.0,0.0,20.0],"centre_q":[],"narrow":[8.49,8.49,8.49],"wide":[8.49,8.49,8.49]}],"g_inputs":[0,1,2,3],"g_sets":[{"centre_p":[-1.0,0.0,1.0],"centre_q":[-1.0,0.0,1.0],"narrow":[0.4,0.4,0.4],"wide":[0.8,0.8,0.8]},{"centre_p":[-1.0,0.0,1.0],"centre_q":[-1.0,0.0,1.0],"narrow":[0.4,0.4,0.4],"wide":[0.8,0.8,0.8]}],"known_g":1.0,"theta_f0":0.0,"theta_g0":4.44537}]
  # literal, exact or robust.
  compensator: "robust"
  # observer_it2_fnn: the compensator's small constant (> 0); hinf_tracking: the
  # delay-term constants eps_j, one per delay term (> 0).
  eps: 0.001
  # oracle (x - x_hat) or output_only.
  error_signal: "oracle"
  # Learning rate of the disturbance bound (>= 0).
  gamma_d: 0.1
  # Learning rate of f's error bound (>= 0).
  gamma_ef: 0.1
  # Learning rate of g's error bound (>= 0).
  gamma_eg: 0.1
  # Learning rate of the f estimate (>= 0).
  gamma_f: 10.0
  # Learning rate of the g estimate (>= 0).
  gamma_g: 10.0
  # Controller gains (companion, last row -kc^T; Hurwitz).
  kc: [169.0,26.0]
  # Observer gains (A - ko C^T: first column -ko; Hurwitz).
  ko: [80.0,1600.0]
  # 0: sgn(s); > 0: tanh(s / smoothing).
  smoothing: 0.0
  # Projection box [-W, W] of the f weights (> 0).
  weight_f_limit: 100.0
  # Upper end of the g weights' box (>= weight_g_min).
  weight_g_max: 8.0
  # Lower end of the g weights' box (> 0: g_hat > 0).
  weight_g_min: 0.3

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
    - {name: controller.gamma_f, min: 1.0, max: 100.0, scale: log}
    - {name: controller.gamma_g, min: 1.0, max: 100.0, scale: log}
