# Seed 001 (Mohammadzadeh & Hashemzadeh 2015), Example 1: the single-link flexible-joint robot in its
# companion coordinates, tracking the prefiltered sine 10/(s+10) sin t under input noise.
# Run:  afc reproduce examples/seed001_flexible_joint/reproduce.yaml --out out/seed001-ex1 --report
format: afc-reproduce
version: 1
reproduction: seed001_flexible_joint
options:
  gains: text            # text (poles -10 / -20) or printed_p (the gains the printed P implies)
  duration: 40.0
  noise_variance: 0.1    # per-sample Gaussian on the input, held 1 ms (specs A15)
  noise_seed: 1
