#!/usr/bin/env bash
# `make bench`: drumseg's engine beside LAMMPS on the same drum (D = 100 mm, L = 10 mm, paper
# beads at volume ratio 1, ~42k spheres, settled, then 8 rpm, dt 2e-5 s, kn 80 N/m, kt 2/7 kn),
# measured one after the other in this one run, so the ratios compare like with like.
# usage: .bench/run.sh BUILD/drumseg [STEPS]
# Writes out/bench/: the settled beds (cached), LAMMPS logs, and results.md (the table).
set -u
drumseg=${1:?usage: .bench/run.sh path/to/drumseg [steps]}
steps=${2:-3000}
here=$(cd "$(dirname "$0")" && pwd)
out=out/bench; mkdir -p "$out"
ncores=$(nproc)

echo "== drumseg engine (1 thread and $ncores threads, $steps timed steps)"
"$drumseg" bench --steps "$steps" --cache "$out/drumseg_bed.ckpt" | tee "$out/drumseg.txt"
d1=$(awk '/^RESULT/ && /threads=1 / {for(i=1;i<=NF;i++) if ($i ~ /^psps=/) print substr($i,6)}' "$out/drumseg.txt")
dn=$(awk -v n="$ncores" '/^RESULT/ && $0 ~ ("threads=" n " ") {for(i=1;i<=NF;i++) if ($i ~ /^psps=/) print substr($i,6)}' "$out/drumseg.txt")
s1=$(awk '/^RESULT/ && /threads=1 / {for(i=1;i<=NF;i++) if ($i ~ /^stream_GBps=/) print substr($i,13)}' "$out/drumseg.txt")
sn=$(awk -v n="$ncores" '/^RESULT/ && $0 ~ ("threads=" n " ") {for(i=1;i<=NF;i++) if ($i ~ /^stream_GBps=/) print substr($i,13)}' "$out/drumseg.txt")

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
  echo
  echo "| code | 1 core | $ncores cores | scaling |"
  echo "|---|---|---|---|"
  echo "| drumseg (OpenMP) | ${d1:--} | ${dn:--} | $(ratio "$dn" "$d1") |"
  echo "| LAMMPS GRANULAR (MPI) | ${l1:--} | ${ln:--} | $(ratio "$ln" "$l1") |"
  echo "| drumseg / LAMMPS | $(ratio "$d1" "$l1") | $(ratio "$dn" "$ln") | |"
  echo
  echo "The host's memory bandwidth right before each drumseg run (a stream over 2 x 8 MiB, GB/s):"
  echo "${s1:--} on 1 core, ${sn:--} on $ncores, scaling $(ratio "$sn" "$s1"). On a shared host a second"
  echo "core often gets little more bandwidth, or less, than one; see docs/performance.md."
} > "$out/results.md"
echo; cat "$out/results.md"
[ -n "$d1" ]
