# Seed 003 (Yu 2004), Section 4, Fig. 4: the gyroscope surrogate (specs A2) stepping psi to 1 under
# the delayed-state disturbance (h = 0.02 s) and w = 2 sin t, with the paper's AFNC (55): the
# H-infinity term plus the fuzzy-neural part (125 rules, composite law B) at rho = 0.1. The tuned
# controller against the paper's values (error polynomial (s + 5)^3, B^T P = B^T P_c5, rho = 0.1,
# c_hat(0) = 10, P1(0) = I) on the paper's scenario (case 0) and on a scenario set: J x1.2 and
# x0.8, delay 0.04 s, a step of 0.5 and w = 3 sin 2t. The cost prices psi - psi_m (not theta).
# What moves (the double and the real error pole, rho, c_hat(0), P1(0)) and the cases are defined
# by the registered target (examples/src/targets/seed003_gyroscope.cpp); this block equals its
# default settings. One evaluation is six 5 s runs of the 375-weight law (~3.7 s on 2 cores), hence
# one local search.
# Run:  afc tune examples/seed003_gyroscope/tune.yaml --out out/seed003_tuned
format: afc-tune-example
version: 1
example: seed003_gyroscope
tuning:
  optimiser:
    - {algorithm: LN_BOBYQA, max_evaluations: 45, initial_step: 0.2}
  aggregate: mean
  threads: 2
  cost: {ise_weight: 1.0e4, effort_weight: 1.0e-3, max_abs_u: paper}   # paper: its own max |u|, case by case
