#!/usr/bin/env bash
# `drumseg calibrate --slurm` against a real single-node Slurm (single_node_slurm.sh): a two-
# evaluation calibration of the bead friction in the known-answer drum, 3 beds per evaluation,
# each evaluation submitted with drumseg submit --slurm. One run task of the first evaluation
# is cancelled mid-way: its figures job, which makes the analyses, waits on every run (afterok)
# and goes with it. The calibration must not wait for it forever: once the queue holds none of
# the evaluation's jobs it analyses the two runs that finished and measures on those. Then the
# same calibration through make, in the same folder, finishes the cancelled run from its
# checkpoint and completes.
# usage: calibrate_slurm_test.sh DRUMSEG_SOURCE_DIR DRUMSEG_BINARY_DIR
set -euo pipefail
src="$1"
bin="$2"
drumseg="$bin/drumseg"
work="$bin/calibrate_slurm"
log() { echo "[calibrate-slurm $(date -u +%H:%M:%S)] $*"; }
fail() { echo "FAIL: $*" >&2; exit 1; }

source "$(dirname "$0")/single_node_slurm.sh"

cal="$work/calib"
mkdir -p "$cal"
# The known-answer drum (30 x 4 mm, paper 16 rpm), half a revolution, the last quarter averaged.
cat >"$cal/base.yaml" <<EOF2
study: calib_slurm_base
extends: $src/tests/study/calibrate_slow/known_answer_base.yaml
run: {revolutions: 0.5}
analysis: {steady_state_revolutions: 0.25}
EOF2
cat >"$cal/calib.yaml" <<EOF2
calibration: slurm_e2e
base: $cal/base.yaml
replicates: 3
targets:
  - {observable: repose_angle_deg, paper_rpm: 16, value: 38, uncertainty: 1}
parameters:
  - {key: material.friction_particle, min: 0.2, max: 0.9, start: 0.35}
optimizer: {algorithm: bobyqa, max_evaluations: 2, tolerance: 0.02}
EOF2
out="$cal/out"
t0=$(date +%s)
"$drumseg" calibrate "$cal/calib.yaml" --out "$out" --slurm --poll-s 1 --cpus-per-task 1 >"$cal/slurm.log" 2>&1 &
calib=$!

# The first evaluation's first run task, cancelled once it is running and a tenth through.
for _ in $(seq 600); do
  ledger=$(ls "$out"/evals/*/slurm/jobs.tsv 2>/dev/null | head -1 || true)
  [ -n "$ledger" ] && awk '$2 == "run"' "$ledger" | grep -q . && break
  kill -0 "$calib" 2>/dev/null || fail "calibrate ended before submitting a run: $(tail -5 "$cal/slurm.log")"
  sleep 0.5
done
eval1=$(dirname "$(dirname "$ledger")")
task=$(awk '$2 == "run" {print $1; exit}' "$ledger")
runDir="$eval1/runs/$(awk '$2 == "run" {print $3; exit}' "$ledger")"
for _ in $(seq 600); do
  f=$(awk '$1 == "fraction" {print $2}' "$runDir/status" 2>/dev/null || true)
  [ -n "$f" ] && awk -v f="$f" 'BEGIN {exit !(f > 0.1)}' && break
  sleep 0.5
done
log "cancelling run task $task of $(basename "$eval1") at fraction ${f:-?}"
scancel "$task"

# The calibration ends by itself, both evaluations measured.
for _ in $(seq 900); do kill -0 "$calib" 2>/dev/null || break; sleep 1; done
if kill -0 "$calib" 2>/dev/null; then
  kill "$calib"
  fail "calibrate --slurm still waiting 15 min after the cancel: $(tail -5 "$cal/slurm.log")"
fi
rc=0
wait "$calib" || rc=$?
[ -s "$out/report.md" ] || fail "no report.md (exit $rc): $(tail -5 "$cal/slurm.log")"
wait_queue_empty 300  # the last evaluation's figures job may still be drawing
[ ! -f "$eval1/figures/.done" ] || fail "the cancelled evaluation's figures job ran although a run was cancelled"
[ ! -f "$runDir/analysis.h5" ] || fail "the cancelled run has an analysis"
n1=$(awk -F, 'NR == 2 {print $(NF - 6)}' "$out/evaluations.csv")  # repose_angle_deg@16_n
[ "$n1" = 2 ] || fail "evaluation 1 measured on $n1 replicates, expected the 2 that finished: $(cat "$out/evaluations.csv")"
[ "$(awk -F, 'NR > 1' "$out/evaluations.csv" | wc -l)" = 2 ] || fail "not 2 evaluations: $(cat "$out/evaluations.csv")"
for e in "$out"/evals/*/; do
  [ -s "$e/slurm/jobs.tsv" ] || fail "evaluation $e was not submitted through Slurm"
done
log "calibrate --slurm (exit $rc) ended $(($(date +%s) - t0)) s after it started, evaluation 1 on 2 of 3 beds"

# Through make, in the same folder: the cancelled run resumes from its checkpoint, the other
# evaluation is reused, and the calibration completes.
rc=0
"$drumseg" calibrate "$cal/calib.yaml" --out "$out" --jobs 2 >"$cal/make.log" 2>&1 || rc=$?
[ -s "$out/report.md" ] || fail "calibrate through make wrote no report.md (exit $rc): $(tail -5 "$cal/make.log")"
grep -q "resuming from checkpoint" "$runDir/log.txt" || fail "the cancelled run did not resume from its checkpoint through make"
[ -f "$runDir/analysis.h5" ] || fail "the cancelled run has no analysis after make"
log "PASS: calibrate --slurm survived a cancelled run task; through make (exit $rc) it resumed and completed"
