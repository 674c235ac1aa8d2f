# The valid starting point of the bad-input catalogue's afc-reproduce cases (tests/bad_input): seed
# 000's drift example shortened to 10 s. `afc reproduce` accepts it.
format: afc-reproduce
version: 1
reproduction: seed000_parameter_drfit
options:
  duration: 10.0
  radius: 1.5
  zeta: 1.0
