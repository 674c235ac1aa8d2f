# Seed 001 (Mohammadzadeh & Hashemzadeh 2015), Example 2: the two-link arm tracking sin t with the
# observer-based ST2FNN controller (robust compensator). The tuned controller against the paper's
# own values (K_c = [169, 26], K_o = [80, 1600], gamma_f = gamma_g = 10, gamma_E = gamma_d = 0.1,
# widths 0.4 / 0.8, sgn switching) on the paper's scenario (case 0) and on a scenario set of
# masses and lengths +-20 %, another initial state and two disturbance seeds. What moves and the
# scenario set are defined by the registered target (examples/src/targets/seed001_two_link_robot.cpp);
# this block equals its default settings. Results: docs/tuning-results.md.
# Run:  afc tune examples/seed001_two_link_robot/tune.yaml --out out/seed001_tuned
format: afc-tune-example
version: 1
example: seed001_two_link_robot
tuning:
  optimiser:
    - {algorithm: GN_CRS2_LM, max_evaluations: 300, seed: 1}
    - {algorithm: LN_BOBYQA, max_evaluations: 120, initial_step: 0.05}
  aggregate: mean
  threads: 2
  cost: {ise_weight: 1.0, effort_weight: 0.0, max_abs_u: paper}   # paper: its own max |u|, case by case
