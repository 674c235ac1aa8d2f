# Seed 002 (Chien et al. 2012), Example 1 case 1: the pendulum with the hybrid direct/indirect
# Petri FNN output-feedback controller, alpha swept as in Fig. 8.
# Run:  afc reproduce examples/seed002_pendulum_alpha_sweep/reproduce.yaml --out out/seed002 --report
format: afc-reproduce
version: 1
reproduction: seed002_pendulum_alpha_sweep
options:
  alphas: [0.1, 0.2, 0.3, 0.5, 0.75, 0.99]
  duration: 20.0
  disturbance_seed: 1     # uniform in [-0.03, 0.03], a fresh draw every 1 ms
  tokens: true            # false: every rule fires (k_a = 0)
