# Seed 000 (Wang, Leu, Hsu 2001), Example 2: the inverted pendulum under 0.3 sin 10t with the
# robust term (y_f = 20, the paper's value) and without it (the non-robust adaptive baseline).
# Run:  afc reproduce examples/seed000_pendulum_robustness/reproduce.yaml --out out/seed000-ex2 --report
format: afc-reproduce
version: 1
reproduction: seed000_pendulum_robustness
options:
  switching_gain: 20.0
  duration: 10.0
