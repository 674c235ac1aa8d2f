# Seed 000 (Wang, Leu, Hsu 2001), Example 1: parameter drift of the gradient law and its cure by
# the generalized projection.
# Run:  afc reproduce examples/seed000_parameter_drift/reproduce.yaml --out out/seed000-drift --report
format: afc-reproduce
version: 1
reproduction: seed000_parameter_drift
options:
  duration: 1000.0   # the gradient estimate passes m_a = 1.5 at t = 192 s
  radius: 1.5      # m_a
  zeta: 1.0        # projection onto the sphere ||a_hat|| = m_a
