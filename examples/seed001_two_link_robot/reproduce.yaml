# Seed 001 (Mohammadzadeh & Hashemzadeh 2015), Example 2: the two-link arm tracking sin t with the
# observer-based ST2FNN controller, for the three readings of the compensator (36).
# Run:  afc reproduce examples/seed001_two_link_robot/reproduce.yaml --out out/seed001 --report
format: afc-reproduce
version: 1
reproduction: seed001_two_link_robot
options:
  forms: [robust, exact, literal]   # specs seed-001 A4
  error_signal: oracle              # or output_only (specs A3 (a))
  duration: 10.0
