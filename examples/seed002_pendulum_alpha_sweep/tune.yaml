# Seed 002 (Chien et al. 2012), Example 1 case 1: the inverted pendulum with the hybrid
# direct/indirect Petri FNN output-feedback controller at the paper's alpha = 0.3. The tuned
# controller against the paper's own values (K_c = [144, 24], K_o = [60, 900], gamma = 5, rho = 20,
# and the specs' varpi = 0.05 and membership widths) on the paper's scenario (case 0) and on a
# scenario set of pole mass and length +-20 %, cart mass +20 %, another initial state and two more
# disturbance seeds. What moves and the scenario set are defined by the registered target
# (examples/src/targets/seed002_pendulum.cpp); this block equals its default settings.
# Results: docs/tuning-results.md.
# Run:  afc tune examples/seed002_pendulum_alpha_sweep/tune.yaml --out out/seed002_tuned
format: afc-tune-example
version: 1
example: seed002_pendulum
tuning:
  optimiser:
    - {algorithm: GN_CRS2_LM, max_evaluations: 300, seed: 1}
    - {algorithm: LN_BOBYQA, max_evaluations: 120, initial_step: 0.05}
  aggregate: mean
  threads: 2
  cost: {ise_weight: 1.0, effort_weight: 0.0, max_abs_u: paper}   # paper: its own max |u|, case by case
