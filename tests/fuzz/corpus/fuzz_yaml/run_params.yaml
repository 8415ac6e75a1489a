# drumseg run parameters, resolved by `drumseg plan` from study 'ci'.
# Do not edit: `drumseg run` refuses a file that no longer matches its run_id.
study: ci
label: "paper_rpm=4 volume_ratio=1"
run_id: paper_rpm4-volume_ratio1-4195e0fb5e2d
bed_id: volume_ratio1-d311c90cb4ce
engine_version: 0.2.0
drum:
  radius_m: 0.015
  length_m: 0.004
  rpm: 10.327955589886445
  paper_rpm: 4
  froude_reference_radius_m: 0.1
beads:
  big:
    d_min_m: 0.0016
    d_max_m: 0.002
  small:
    d_min_m: 8e-04
    d_max_m: 9e-04
material:
  density_kgpm3: 2500
  restitution: 0.9
  friction_particle: 0.4
  friction_cylinder: 0.9
  friction_faceplate: 0.4
contact:
  kn_Npm: 80
  kt_Npm: 22.857142857142854
  collision_time_s: 0
  kt_over_kn: 0.2857142857142857
integration:
  dt_s: 2e-05
  gravity_mps2: 9.81
  skin_m: 2e-04
  max_overlap_fraction: 0.5
  threads: 1
fill:
  fill_fraction: 0.5
  volume_ratio: 1
  packing_fraction: 0.6
  seed: 1
  settle_kinetic_energy_J: 1e-10
  max_settle_time_s: 0.5
run:
  revolutions: 1.5
  frames_per_revolution: 10
  checkpoint_every_revolutions: 0.5
