# studies/free_flight_d200.yaml: the paper's drum (200 x 10 mm, ~160k beads) at 56 and 80 rpm
# (Fr 0.35 and 0.72), ratio 1, one revolution and the burst after it, to classify the regime there from measured
# free flight (study/analysis/free_flight.h; docs/evidence.md). One revolution: the flow of a
# drum started from rest at this speed has reached the shoulder and thrown its curtain well
# before then (the 3-revolution runs of studies/validation_d200.yaml show their 80 rpm angle
# from revolution 0.5 on, docs/validation.md); the steady-state window is its second half.
study: free_flight_d200
description: "paper drum 200 x 10 mm, 56 and 80 rpm, ratio 1, 1 revolution + a 50 ms burst: free flight at Fr 0.35 and 0.72"
extends: validation_d200.yaml

integration:
  threads: 2           # each run uses both cores of a 2-core machine (make -j1: one after the other)

run:
  revolutions: 1
  checkpoint_every_revolutions: 0.25

analysis:
  steady_state_revolutions: 0.5

matrix:
  drum.paper_rpm: [56, 80]
  fill.volume_ratio: [1]
