#!/usr/bin/env bash
# `make rolling-check`: drumseg's epsd2 rolling resistance against LAMMPS's `rolling sds`
# (k_roll = k_t, gamma_roll = 0, the same elastic-plastic spring) on one small drum, both codes
# in this one run, the dynamic angle of each measured by the same ruler (drumseg's analysis;
# `drumseg repose` for the LAMMPS dumps) over the same window, with and without rolling.
#
# Case (studies/lammps_rolling_check.yaml): D = 40 mm, L = 4 mm, paper beads at volume ratio 1,
# paper 8 rpm Froude-scaled (17.9 rpm), 1.5 revolutions, angle over the last revolution
# (21 frames 1/20 revolution apart), kn = 80 N/m, kt = 2/7 kn, restitution 0.9, tangential
# damping 2/7 of the normal (drumseg's Table 1 rule), mu 0.4 / 0.9 / 0.4, rolling mu_r = 0.1 at
# bead-bead contacts only (LAMMPS's walls take the rolling from the bead's own spin). Each code
# settles its own bed (drumseg levels it to the fill line; LAMMPS does not).
# usage: .bench/lammps/rolling_check.sh BUILD/drumseg   (writes out/rolling_check/; ~25 min on 2 cores)
set -eu
drumseg=$(realpath "${1:?usage: rolling_check.sh path/to/drumseg}")
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
out="$top/out/rolling_check"
mkdir -p "$out/lammps"
MU_R=0.1
RPM=$(python3 -c "import math; print(8 * math.sqrt(0.1 / 0.02))")
STEPS=251558 DUMP_EVERY=8385   # 1.5 revolutions; a dump every 1/20 revolution
FIRST_DUMP=10                  # revolution 0.5 on: the window drumseg averages

echo "== drumseg: studies/lammps_rolling_check.yaml (epsd2 mu_r $MU_R and none)"
"$drumseg" plan "$top/studies/lammps_rolling_check.yaml" --out "$out/drumseg" --no-calibrate
make --no-print-directory -j"$(nproc)" -f "$out/drumseg/study.mk" analysis

lammps() {  # TAG ROLLING: settle, then rotate with dumps
  local tag=$1 rolling=$2 w="$out/lammps/$1"
  mkdir -p "$w/dumps"
  cp "$here/gen_drum.py" "$w/"
  local model=(--D 0.04 --L 0.004 --tag "$tag" --rolling "$rolling" --xgammat 0.2857142857142857 --limit-damping
               --procs "1 1 1")
  if [ ! -f "$w/settled.$tag.restart" ]; then
    (cd "$w" && python3 gen_drum.py settle "${model[@]}" --phi 0.6 >/dev/null &&
      lmp -in "in.settle.$tag" -log "log.settle.$tag" > "screen.settle.$tag")
  fi
  if ! grep -q "Total wall time" "$w/screen.rotate.$tag" 2>/dev/null; then
    (cd "$w" && python3 gen_drum.py rotate "${model[@]}" --rpm "$RPM" --steps "$STEPS" \
      --restart-in "settled.$tag.restart" --dump-every "$DUMP_EVERY" --dump-file 'dumps/dump.*.txt' \
      --thermo 10000 >/dev/null && lmp -in "in.rotate.$tag" -log "log.rotate.$tag" > "screen.rotate.$tag")
  fi
}
command -v lmp >/dev/null || { echo "LAMMPS is not installed (.setup/deps.sh bench)" >&2; exit 1; }
echo "== LAMMPS: the same drum with rolling sds (mu_r $MU_R) and without (in the background)"
lammps rolling "$MU_R" & lammps none 0 & wait

# LAMMPS: the window's dumps through drumseg's ruler. Dumps are named by LAMMPS's absolute step;
# the rotation started where the settling ended.
lammpsAngle() {
  local w="$out/lammps/$1" step0 files=()
  step0=$(sed -n 's/^SETTLE END at step \([0-9]*\).*/\1/p' "$w/screen.settle.$1")
  for f in $(python3 -c "
import math
rev = 60.0 / $RPM / 2e-5
first = math.ceil(($step0 + 0.5 * rev) / $DUMP_EVERY); last = ($step0 + $STEPS) // $DUMP_EVERY
print(' '.join('dumps/dump.%d.txt' % (k * $DUMP_EVERY) for k in range(first, last + 1)))"); do files+=("$w/$f"); done
  "$drumseg" repose "${files[@]}" --drum-radius-m 0.02 > "$w/repose.txt"
  awk '/^MEAN/ {sub(/^MEAN /, ""); print}' "$w/repose.txt"
}
# drumseg: the per-frame angles of the run's analysis (lacey.csv) over the same window.
drumsegAngle() {
  awk -F, 'NR == 1 {for (i = 1; i <= NF; ++i) if ($i == "repose_angle_deg") c = i}
    NR > 1 && $1 >= 0.4999 {s += $c; s2 += $c * $c; n++}
    END {m = s / n; sd = sqrt((s2 - n * m * m) / (n - 1)); printf "angle_deg=%.3f sd_deg=%.3f sem_deg=%.3f frames=%d", m, sd, sd / sqrt(n), n}' \
    "$out"/drumseg/runs/model"$1"-*/lacey.csv
}
{
  echo "# Rolling resistance: drumseg epsd2 beside LAMMPS rolling sds, $(date -u +%Y-%m-%d)"
  echo
  echo "D = 40 mm, L = 4 mm, 17.9 rpm (paper 8 rpm), dynamic angle over revolutions 0.5-1.5 (21 frames)."
  echo
  echo "| rolling | drumseg (deg) | LAMMPS (deg) | drumseg - LAMMPS (deg) |"
  echo "|---|---|---|---|"
  mean() { echo "$1" | sed -n 's/.*angle_deg=\([^ ]*\).*/\1/p'; }
  for case in "epsd2 rolling" "none none"; do
    set -- $case
    d=$(drumsegAngle "$1"); l=$(lammpsAngle "$2")
    echo "| $1 | $d | $l | $(awk -v a="$(mean "$d")" -v b="$(mean "$l")" 'BEGIN {printf "%.2f", a - b}') |"
  done
} > "$out/results.md"
cat "$out/results.md"
