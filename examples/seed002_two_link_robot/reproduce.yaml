# Seed 002 (Chien et al. 2012), Example 2: the two-link rigid arm with gravity from the four initial
# states of Table 1. The paper publishes no design values for this example.
# Run:  afc reproduce examples/seed002_two_link_robot/reproduce.yaml --out out/seed002-robot --report
format: afc-reproduce
version: 1
reproduction: seed002_two_link_robot
options:
  alpha: 1.0     # the best of the grid alpha in {0.9, 0.99, 1} x rho in {0.5, 2, 5}: 3 of 4 cases bounded
  rho: 0.5
  duration: 20.0
