# studies/reduced.yaml: the default `make`. All 7 paper speeds x 3 volume ratios, 3 replicates
# of each (63 runs), with the paper's beads and contact law, in a drum small enough that `make`
# (with -j2) finishes within an hour on a 2-core machine.
#
# What was reduced, and why:
#   - Drum radius 15 mm instead of 100 mm, faceplate spacing 4 mm (two big diameters) instead
#     of 10 mm: about 800-1500 beads per run instead of ~150k. The cost of a run is beads x
#     steps; beads grow as R^2 and, at a fixed Froude number, the steps of a revolution as
#     sqrt(R), so a run costs ~R^2.5: the 15 mm drum is half the 20 mm drum of drumseg 0.2.
#     That buys the 3 replicates (independently filled beds) that give every number of
#     cases.csv its confidence interval: one larger drum without replicates cannot tell an
#     effect from bed-to-bed noise. docs/validation.md runs the paper's drum itself. L stays
#     4 mm: at L = 4, 6, 8, 10 mm this drum's 2 rpm angle (27.7 to 25.9 deg, intervals
#     overlapping), bulk M and radial core do not move resolvably (docs/validation.md), and 10 mm
#     costs 2.5 times as much.
#   - Speeds Froude-scaled: drum.paper_rpm is the paper's speed and the simulated speed is
#     rpm = paper_rpm x sqrt(0.1 / 0.015) (5.2 ... 207 rpm), so each run keeps the paper run's
#     Froude number Fr = R omega^2 / g.
#   - 2.5 revolutions per run (the paper: ten and more), the last one averaged as the steady
#     state. The radial core forms within about one revolution (paper section 4.1); a run
#     whose index has not settled by then is reported as "no steady state", not averaged
#     over. The ten-revolution sun pattern of Fig. 5 is a paper-size result.
#   - Settling capped at 1 s simulated per phase (the beds here settle in ~0.2 s).
# Cost: `drumseg plan studies/reduced.yaml` prints it from a speed probe of every run;
# README.md gives the measured wall time of `make`.
study: reduced
description: "7 speeds x 3 ratios x 3 replicates, 30 x 4 mm drum, Froude-scaled speeds, 2.5 revolutions"

drum:
  radius_m: 0.015
  length_m: 0.004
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
  threads: 1           # one core per run; make -j2 runs two at once
  # The fast (cataracting) runs in a small drum see transient overlaps slightly above a quarter
  # of a small radius with kn = 80 N/m; half a radius still catches a blow-up.
  max_overlap_fraction: 0.5

fill:
  fill_fraction: 0.5
  packing_fraction: 0.6
  seed: 1
  max_settle_time_s: 1.0

run:
  revolutions: 2.5
  replicates: 3        # each case from 3 independently filled beds
  frames_per_revolution: 12
  checkpoint_every_revolutions: 0.5

analysis:
  cell_size_m: 0.003   # 10 cells across the drum, ~60 equivalent small beads per full cell
  min_occupancy: 10
  steady_state_revolutions: 1

matrix:
  # Slowest first, so make -j2 starts the longest runs first.
  drum.paper_rpm: [2, 4, 8, 16, 32, 56, 80]
  fill.volume_ratio: [1, 1/2, 1/3]
