# Seed 003 (Yu 2004), Section 4: unit step of the gyroscope's psi under a delayed-state disturbance
# and w = 2 sin t, rho = 0.5 (Fig. 3) and 0.1 (Fig. 4), without (54) and with (55) the
# fuzzy-neural part, on the spec's surrogate plant.
# Run:  afc reproduce examples/seed003_gyroscope/reproduce.yaml --out out/seed003 --report
format: afc-reproduce
version: 1
reproduction: seed003_gyroscope
options:
  rhos: [0.5, 0.1]
  fuzzy_neural_law: composite   # or gradient (specs seed-003 5.7, modes B and C)
  sample_time: 1.0e-3           # the 375 x 375 P1 update costs ~0.19 ms per sample
  duration: 5.0
