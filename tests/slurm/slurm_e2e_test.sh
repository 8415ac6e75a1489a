#!/usr/bin/env bash
# End to end against a real Slurm on this machine: a single-node cluster (this host as
# controller and node, munge, no accounting) started here, studies/ci.yaml submitted with
# `drumseg submit --slurm`, one run cancelled mid-way with SIGTERM and resubmitted; then the
# outputs are compared with those of `make study` (the EndToEnd test's folder, or one made
# here): the same run ids, run.h5 datasets bit for bit, summary.csv and figures byte for byte.
# Starts munged, slurmctld and slurmd itself and stops only those, by pid.
# usage: slurm_e2e_test.sh DRUMSEG_SOURCE_DIR DRUMSEG_BINARY_DIR
set -euo pipefail
src="$1"
bin="$2"
drumseg="$bin/drumseg"
work="$bin/slurm_e2e"
study="$src/studies/ci.yaml"
log() { echo "[slurm-e2e $(date -u +%H:%M:%S)] $*"; }
fail() { echo "FAIL: $*" >&2; exit 1; }

source "$(dirname "$0")/single_node_slurm.sh"

# The reference: `make study` with the same thread count (the EndToEnd test's folder if it ran).
ref="$bin/e2e_ci"
if [ ! -f "$ref/figures/.done" ]; then
  ref="$work/make"
  log "no EndToEnd output: running the ci study with make into $ref"
  m0=$(date +%s)
  "$drumseg" plan "$study" --out "$ref" >/dev/null
  make --no-print-directory -j2 -f "$ref/study.mk" all >"$work/make.log" 2>&1 || fail "make study failed ($work/make.log)"
  log "make study took $(($(date +%s) - m0)) s"
fi

# Bad input first: an unknown partition is refused by sbatch and reported, nothing stays queued.
out="$work/out"
if msg=$("$drumseg" submit "$study" --slurm --out "$out" --partition nope 2>&1); then fail "unknown partition accepted"; fi
grep -q "sbatch refused the beds job" <<<"$msg" || fail "unclear message for an unknown partition: $msg"
[ -z "$(squeue -h -o %i)" ] || fail "jobs left queued after a refused submission"

t0=$(date +%s)
"$drumseg" submit "$study" --slurm --out "$out" --max-parallel 1 --cpus-per-task 1 | tee "$work/submit1.txt"
first=$(head -1 "$out/slurm/runs-1.txt")
firstDir=$(dirname "$first")
array=$(awk '$2 == "run" {split($1, a, "_"); print a[1]; exit}' "$out/slurm/jobs.tsv")
# Cancel the first run once it is a third of the way through (its status file says so).
for _ in $(seq 600); do
  f=$(awk '$1 == "fraction" {print $2}' "$firstDir/status" 2>/dev/null || true)
  [ -n "$f" ] && awk -v f="$f" 'BEGIN {exit !(f > 0.33)}' && break
  sleep 0.5
done
log "cancelling task ${array}_0 at fraction $f"
scancel "${array}_0"
for _ in $(seq 60); do grep -q "stopped by SIGTERM" "$firstDir/log.txt" 2>/dev/null && break; sleep 0.5; done
grep -q "stopped by SIGTERM" "$firstDir/log.txt" || fail "no checkpoint on SIGTERM: $(tail -3 "$firstDir/log.txt")"
[ -f "$firstDir/checkpoint.bin" ] || fail "no checkpoint.bin after SIGTERM"
wait_queue_empty 900  # the other runs finish; the figures job is cancelled (its dependency failed)
[ ! -f "$out/figures/.done" ] || fail "figures made although a run was cancelled"
"$drumseg" status "$study" --out "$out" | tee "$work/status1.txt"
# No accounting here: the cancelled task's final state comes from its job log (issue 31).
grep -q "Slurm job ${array}_0 left the queue: CANCELLED (its log " "$work/status1.txt" ||
  fail "status does not show the cancelled task's final state: $(cat "$work/status1.txt")"
grep -q "Slurm job ${array}_1 left the queue: COMPLETED (its log " "$work/status1.txt" ||
  fail "status does not show a finished task's final state: $(cat "$work/status1.txt")"

"$drumseg" submit "$study" --slurm --out "$out" --max-parallel 1 | tee "$work/submit2.txt"
grep -q "3 runs done, 0 already queued, 1 submitted" "$work/submit2.txt" || fail "resubmission: $(cat "$work/submit2.txt")"
wait_queue_empty 900
t1=$(date +%s)
log "submitted chain finished in $((t1 - t0)) s (including the cancelled run's first part)"
grep -q "resuming from checkpoint" "$firstDir/log.txt" || fail "the cancelled run did not resume: $(cat "$firstDir/log.txt")"
[ -f "$out/figures/.done" ] || fail "no figures: $(ls "$out/slurm/logs"; cat "$out"/slurm/logs/figures-*.out)"

# Same runs, same bits.
[ "$(ls "$ref/runs")" = "$(ls "$out/runs")" ] || fail "run ids differ: $(ls "$ref/runs") vs $(ls "$out/runs")"
for run in $(ls "$out/runs"); do
  h5diff --exclude-path /parameters/provenance "$ref/runs/$run/run.h5" "$out/runs/$run/run.h5" >/dev/null ||
    fail "run.h5 of $run differs from make's: $(h5diff --exclude-path /parameters/provenance -q "$ref/runs/$run/run.h5" "$out/runs/$run/run.h5" 2>&1 | head -5)"
done
cmp "$ref/summary.csv" "$out/summary.csv" || fail "summary.csv differs"
n=0
for png in "$ref"/figures/*.png; do
  cmp "$png" "$out/figures/$(basename "$png")" || fail "figure $(basename "$png") differs"
  n=$((n + 1))
done
[ "$n" -gt 10 ] || fail "only $n figures to compare"

# A complete study: nothing submitted, and said so.
msg=$("$drumseg" submit "$study" --slurm --out "$out")
grep -q "is complete" <<<"$msg" || fail "complete study: $msg"
[ -z "$(squeue -h -o %i)" ] || fail "a complete study submitted jobs"
log "PASS: 4 runs, $n figures equal to make's; the cancelled run resumed bit for bit"
