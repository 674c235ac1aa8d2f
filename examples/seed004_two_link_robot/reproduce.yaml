# Seed 004 (Song, Fang, Liu, Lu 2020), Section 5: the two-link robot tracking sin t on both joints.
# Run:  afc reproduce examples/seed004_two_link_robot/reproduce.yaml --out out/seed004 --report
format: afc-reproduce
version: 1
reproduction: seed004_two_link_robot
options:
  unbounded: true            # the run without an input bound (the paper's max u = 333.7)
  bounds: [150, 100, 50]     # u_M of the tanh bound (36)
  duration: 10.0
