#!/usr/bin/env bash
# `make bench`: drumseg's engine beside LAMMPS on the same drum (D = 100 mm, L = 10 mm, paper
# beads at volume ratio 1, ~42k spheres, settled, then 8 rpm, dt 2e-5 s, kn 80 N/m, kt 2/7 kn),
# measured one after the other in this one run, so the ratios compare like with like.
# usage: .bench/run.sh BUILD/drumseg [STEPS]   (BENCH_ROUNDS=N: drumseg rounds, default 3)
# Writes out/bench/: the settled beds (cached), LAMMPS logs, and results.md (the table).
set -u
drumseg=${1:?usage: .bench/run.sh path/to/drumseg [steps]}
steps=${2:-3000}
here=$(cd "$(dirname "$0")" && pwd)
out=out/bench; mkdir -p "$out"
ncores=$(nproc)

rounds=${BENCH_ROUNDS:-3}
echo "== drumseg engine ($rounds rounds of 1 thread and $ncores threads, $steps timed steps each)"
"$drumseg" bench --steps "$steps" --rounds "$rounds" --cache "$out/drumseg_bed.ckpt" | tee "$out/drumseg.txt"
# field NAME from the MEDIAN line of thread count T
median() { awk -v t="$1" -v k="$2" '/^MEDIAN/ && $0 ~ ("threads=" t " ") {for(i=1;i<=NF;i++) if (index($i, k "=") == 1) print substr($i, length(k) + 2)}' "$out/drumseg.txt"; }
d1=$(median 1 psps); dn=$(median "$ncores" psps)
dnlo=$(median "$ncores" speedup_lowest); dnhi=$(median "$ncores" speedup_highest); dnx=$(median "$ncores" speedup)
d1lo=$(median 1 psps_lowest); d1hi=$(median 1 psps_highest); dnplo=$(median "$ncores" psps_lowest); dnphi=$(median "$ncores" psps_highest)
# one line per round: rates, ratio and the host probes
roundsText=$(awk -v n="$ncores" '/^RESULT/ {r=""; t=""; p=""; g=""; for(i=1;i<=NF;i++) {if ($i ~ /^round=/) r=substr($i,7)+0; if ($i ~ /^threads=/) t=substr($i,9); if ($i ~ /^psps=/) p=substr($i,6); if ($i ~ /^stream_GBps=/) g=substr($i,13)}
  if (t == 1) {one[r]=p; s1[r]=g} else if (t == n) {all[r]=p; sn[r]=g; if (r > last) last=r}}
  END {for (r = 1; r <= last; r++) printf "| %d | %s | %s | %.2f | %s | %s |\n", r, one[r], all[r], all[r] / one[r], s1[r], sn[r]}' "$out/drumseg.txt")

l1=""; ln=""
if command -v lmp >/dev/null && command -v mpirun >/dev/null; then
  w="$out/lammps"; mkdir -p "$w"; cp "$here"/lammps/*.sh "$here"/lammps/*.py "$w"/
  if [ ! -f "$w/settled.D100.restart" ]; then
    echo "== LAMMPS: settling its bed once (cached in $w, a few minutes)"
    bash "$w/run_settle.sh" D100 0.1 0.622 "$ncores" || echo "LAMMPS settle failed, see $w/screen.settle.D100"
  fi
  if [ -f "$w/settled.D100.restart" ]; then
    echo "== LAMMPS (1 process and $ncores MPI ranks, $steps timed steps)"
    modes="serial-bin"; [ "$ncores" -ge 2 ] && modes="serial-bin mpi2-bin"
    bash "$w/bench.sh" D100 0.1 settled.D100.restart "$steps" 500 "$modes" | tee "$out/lammps.txt"
    l1=$(awk '/serial-bin/ && $1 ~ /^log/ {print $7}' "$out/lammps.txt")
    ln=$(awk '/mpi2-bin/ && $1 ~ /^log/ {print $7}' "$out/lammps.txt")
  fi
else
  echo "== LAMMPS not installed (Debian package lammps + openmpi-bin): drumseg numbers only"
fi

ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (a != "" && b != "" && b > 0) printf "%.2f", a / b; else printf "-" }'; }
{
  echo "# Engine speed, $(date -u +%Y-%m-%d), $(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'))"
  echo
  echo "Rotation onset of the settled bed at 8 rpm, $steps timed steps, particle-steps per second."
  echo "drumseg: the median of $rounds rounds (each round runs 1 and $ncores threads, one after the"
  echo "other; its scaling compares those two runs). LAMMPS: one run each."
  echo
  echo "| code | 1 core | $ncores cores | scaling |"
  echo "|---|---|---|---|"
  echo "| drumseg (OpenMP) | ${d1:--} | ${dn:--} | ${dnx:--} |"
  echo "| LAMMPS GRANULAR (MPI) | ${l1:--} | ${ln:--} | $(ratio "$ln" "$l1") |"
  echo "| drumseg / LAMMPS | $(ratio "$d1" "$l1") | $(ratio "$dn" "$ln") | |"
  echo
  echo "drumseg over the rounds: 1 core ${d1lo:--} to ${d1hi:--}, $ncores cores ${dnplo:--} to ${dnphi:--},"
  echo "scaling ${dnlo:--} to ${dnhi:--}. Each round, with the host's memory bandwidth right before"
  echo "each run (a stream over 2 x 8 MiB, GB/s):"
  echo
  echo "| round | 1 core | $ncores cores | scaling | stream, 1 core | stream, $ncores cores |"
  echo "|---|---|---|---|---|---|"
  echo "$roundsText"
  echo
  echo "On a shared host a second core often gets little more bandwidth, or less, than one, and"
  echo "the speed changes from second to second; see docs/performance.md."
} > "$out/results.md"
echo; cat "$out/results.md"
[ -n "$d1" ]
