# studies/lammps_rolling_check.yaml: drumseg's half of the LAMMPS cross-check of rolling
# resistance (.bench/lammps/rolling_check.sh runs both codes and compares the dynamic angles).
#
# The case both codes run: D = 40 mm, L = 4 mm, the paper's beads at volume ratio 1 (about
# 2,600), the paper's 8 rpm Froude-scaled to this drum (17.9 rpm), 1.5 revolutions, the angle
# averaged over the last revolution. Contact model as the LAMMPS anchor (kn = 80 N/m,
# kt = 2/7 kn, restitution 0.9) with epsd2 rolling resistance mu_r = 0.1 at bead-bead contacts
# only: LAMMPS's wall/gran takes a wall contact's rolling from the bead's own spin, not relative
# to the turning drum (../shared/DESIGN.md), so the walls have none here. The matrix gives the
# control without rolling resistance too.
study: lammps_rolling_check
description: "LAMMPS cross-check: epsd2 rolling (mu_r 0.1, bead-bead) and none, D 40 mm, paper 8 rpm"

drum:
  radius_m: 0.02
  length_m: 0.004
  froude_reference_radius_m: 0.1
  paper_rpm: 8

beads:
  big: {d_min_m: 1.6e-3, d_max_m: 2.0e-3}
  small: {d_min_m: 0.8e-3, d_max_m: 0.9e-3}

material:
  friction_particle: 0.4
  friction_cylinder: 0.9
  friction_faceplate: 0.4
  rolling_friction_particle: 0.1
  rolling_friction_cylinder: 0
  rolling_friction_faceplate: 0

contact:
  kn_Npm: 80

integration:
  dt_s: 2.0e-5
  threads: 1

fill:
  fill_fraction: 0.5
  volume_ratio: 1
  packing_fraction: 0.6
  seed: 1
  max_settle_time_s: 0.5

run:
  revolutions: 1.5
  frames_per_revolution: 20
  checkpoint_every_revolutions: 0.5

analysis:
  cell_size_m: 0.004
  min_occupancy: 5
  steady_state_revolutions: 1

matrix:
  contact.rolling.model: [epsd2, none]
