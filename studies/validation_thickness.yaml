# studies/validation_thickness.yaml: does the reduced drum's thickness move its numbers? The 2 rpm
# (Froude-scaled) repose angle and bulk index of the reduced study's drum (R = 15 mm) at faceplate
# spacings L = 4 (the reduced study's), 6, 8 and 10 mm (the paper's), 3 replicates each. Part of
# `make validation` (docs/validation.md); `drumseg plan` prints the cost.
#
# Short runs: 1.5 revolutions, the last 0.5 averaged. At 2 paper rpm the bed's index settles within
# about one revolution in this drum (docs/evidence.md: steady from 1.1-1.6 revolutions at 2.5), and
# the dynamic angle is a time average over 0.5 revolution, past the first avalanche.
study: validation_thickness
description: "2 rpm, ratio 1, 30 mm drum, L = 4, 6, 8, 10 mm, 3 replicates, 1.5 revolutions"

# As studies/reduced.yaml except the faceplate spacing, which the matrix sweeps.
drum:
  radius_m: 0.015
  froude_reference_radius_m: 0.1

beads:
  big: {d_min_m: 1.6e-3, d_max_m: 2.0e-3}
  small: {d_min_m: 0.8e-3, d_max_m: 0.9e-3}

material:
  density_kgpm3: 2500
  restitution: 0.9
  friction_particle: 0.4
  friction_cylinder: 0.9
  friction_faceplate: 0.4

contact:
  kn_Npm: 80

integration:
  dt_s: 2.0e-5
  threads: 1
  max_overlap_fraction: 0.5

fill:
  fill_fraction: 0.5
  packing_fraction: 0.6
  seed: 1
  max_settle_time_s: 1.0

run:
  revolutions: 1.5
  replicates: 3
  frames_per_revolution: 12
  checkpoint_every_revolutions: 0.5

analysis:
  cell_size_m: 0.003
  min_occupancy: 10
  steady_state_revolutions: 0.5

matrix:
  drum.length_m: [0.004, 0.006, 0.008, 0.01]
  drum.paper_rpm: [2]
  fill.volume_ratio: [1]
