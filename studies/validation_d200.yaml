# studies/validation_d200.yaml: the paper's drum (D x L = 200 x 10 mm, ~150k beads), the paper's
# beads, contact law and time step, at the two fast speeds where the paper's key finding lives
# (56 rpm: no reverse segregation; 80 rpm: reverse segregation; Figs. 7 and 8(e)-(f)), volume
# ratio 1, 3 revolutions. Part of `make validation` (docs/validation.md); `drumseg plan` prints
# the cost.
study: validation_d200
description: "paper drum 200 x 10 mm, 56 and 80 rpm, ratio 1, 3 revolutions"

drum:
  radius_m: 0.1
  length_m: 0.01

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
  # kn = 80 N/m is what the paper's time step allows (dt = 1/10 of the collision period) and it
  # is soft for this drum: a bed 100 mm deep presses beads into each other by a quarter of a
  # small radius at rest, and the first cataracting impacts at 56 and 80 rpm press them by more
  # than half (0.51 and 0.53 measured, where a limit of 0.5 stopped both runs at 0.3 revolution).
  # 0.9 still stops a blow-up before two beads could pass through each other.
  max_overlap_fraction: 0.9

fill:
  fill_fraction: 0.5
  packing_fraction: 0.6
  seed: 1
  max_settle_time_s: 1.0

run:
  revolutions: 3
  frames_per_revolution: 12
  checkpoint_every_revolutions: 0.25

analysis:
  cell_size_m: 0.01    # the paper's Fig. 4 grid
  steady_state_revolutions: 1

matrix:
  drum.paper_rpm: [56, 80]
  fill.volume_ratio: [1]
