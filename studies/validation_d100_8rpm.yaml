# studies/validation_d100_8rpm.yaml: the same 100 x 10 mm drum at a cascading speed (8 paper rpm,
# Froude-matched: 11.3 rpm), volume ratio 1, 1.5 revolutions (the last 0.5 averaged): the
# reduced study's trend of index, repose angle and radial core against a thicker, larger drum.
# Part of `make validation`.
study: validation_d100_8rpm
description: "100 x 10 mm drum, 8 paper rpm (Froude-matched), ratio 1, 1.5 revolutions"

drum:
  radius_m: 0.05
  length_m: 0.01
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
  kn_Npm: 80           # as studies/paper.yaml; kt = 2/7 kn

integration:
  dt_s: 2.0e-5
  threads: 1           # one core per run: make -j2 runs the two runs side by side
  # The bed is half as deep as the paper drum's, where kn = 80 N/m pressed the bottom beads a
  # quarter of a small radius at rest; half a radius still stops a blow-up.
  max_overlap_fraction: 0.5

fill:
  fill_fraction: 0.5
  packing_fraction: 0.6
  seed: 1
  max_settle_time_s: 1.0

run:
  revolutions: 1.5
  frames_per_revolution: 12
  checkpoint_every_revolutions: 0.25

analysis:
  cell_size_m: 0.005
  steady_state_revolutions: 0.5

matrix:
  drum.paper_rpm: [8]
  fill.volume_ratio: [1]
