# Seed 002 (Chien et al. 2012), Example 1 case 2: two inverted pendulums on carts coupled by a
# spring, each tracking a sum of two sines, under uniform disturbances in [-0.03, 0.03].
# Run:  afc reproduce examples/seed002_coupled_pendulums/reproduce.yaml --out out/seed002-case2 --report
format: afc-reproduce
version: 1
reproduction: seed002_coupled_pendulums
options:
  alphas: [0.3, 0.99]   # alpha is not stated for case 2; 0.3 is case 1's value
  duration: 20.0
