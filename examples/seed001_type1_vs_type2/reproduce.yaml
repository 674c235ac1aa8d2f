# Seed 001 (Mohammadzadeh & Hashemzadeh 2015), Table 1: type-1 against type-2 sets on Example 2
# (two-link arm) and Example 3 (coupled pendulums with a moving spring). T_P is not given.
# Run:  afc reproduce examples/seed001_type1_vs_type2/reproduce.yaml --out out/seed001-table1 --report
format: afc-reproduce
version: 1
reproduction: seed001_type1_vs_type2
options:
  example2_duration: 10.0
  example3_duration: 5.0
  type1_width: 0.6       # the type-1 comparator's single width (the type-2 interval is [0.4, 0.8])
