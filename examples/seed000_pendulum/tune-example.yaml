# Seed 000 (Wang, Leu, Hsu 2001), Example 2, through the generic tuning engine: the inverted
# pendulum tracking (pi/30) sin t under 0.3 sin 10t with the robust FNN (125 rules). The tuned
# controller against the paper's own values (gamma = 10, a double pole at -1, Q = 10 I, y_f = 20,
# phi = 0) on the paper's scenario (case 0) and on a scenario set: masses x0.8 and x1.2, pole
# length x1.2, x(0) = (-pi/30, 0) and a uniform disturbance. What moves (tune.yaml's five tunables,
# same boxes) and the cases are defined by the registered target
# (examples/src/targets/seed000_pendulum.cpp); this block equals its default settings. The cost is
# tune.yaml's (10^4 ISE + 10^-3 mean u^2) without its b_hat-floor constraint, which the paper's
# values break (the comparison needs the paper's cost to be a price, not a penalty).
# tune.yaml (format afc-tune) stays the README's demo of the seed-000 tuner.
# Run:  afc tune examples/seed000_pendulum/tune-example.yaml --out out/seed000_tuned
format: afc-tune-example
version: 1
example: seed000_pendulum
tuning:
  optimiser:
    - {algorithm: GN_CRS2_LM, max_evaluations: 200, seed: 1}
    - {algorithm: LN_BOBYQA, max_evaluations: 80, initial_step: 0.05}
  aggregate: mean
  threads: 2
  cost: {ise_weight: 1.0e4, effort_weight: 1.0e-3, max_abs_u: paper}   # paper: its own max |u|, case by case
