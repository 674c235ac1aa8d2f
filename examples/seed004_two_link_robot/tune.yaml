# Seed 004 (Song, Fang, Liu, Lu 2020), Section IV-B: the two-link robot tracking sin t on both
# joints with the regularised inverse, the delta term and the tanh input bound u_M = 150. The tuned
# controller against the paper's values (lambda = 25, K_0 = 15, eta_f = eta_g = 0.5, eta_0 = 0.2,
# eps_0 = 1e-3, epsbar = 0.2, widths 0.6) on the paper's scenario (case 0) and on a scenario set:
# end-effector mass x1.2 and x0.8, l_ce = 0.6, q(0) = (-0.5, -0.25) and a torque disturbance
# 2 sin 3t. u_M is the actuator's and does not move. What moves and the cases are defined by the
# registered target (examples/src/targets/seed004_two_link_robot.cpp); this block equals its
# default settings.
# Run:  afc tune examples/seed004_two_link_robot/tune.yaml --out out/seed004_tuned
format: afc-tune-example
version: 1
example: seed004_two_link_robot
tuning:
  optimiser:
    - {algorithm: GN_CRS2_LM, max_evaluations: 250, seed: 1}
    - {algorithm: LN_BOBYQA, max_evaluations: 80, initial_step: 0.05}
  aggregate: mean
  threads: 2
  cost: {ise_weight: 1.0e4, effort_weight: 1.0e-3, max_abs_u: paper}   # paper: its own max |u|, case by case
