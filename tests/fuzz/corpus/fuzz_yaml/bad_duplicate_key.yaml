study: dup
drum:
  radius_m: 0.015
  radius_m: 0.05
  length_m: 0.004
