#!/bin/sh
# Memory bandwidth of this host for the roofline of the step (docs/performance.md): a STREAM
# triad on 1 and 2 threads, median of 5 repetitions. DRAM: three arrays of 2 GiB each (6 GiB,
# over 4x the 508 MiB L3 the guest reports). Then two working sets the size of the step's hot
# arrays (docs/performance.md): 3 x 6 MiB (the 41k bench, ~17 MB) and 3 x 22 MiB (the 160k
# drum, ~67 MB), which the caches partly hold.
# Usage: .bench/stream.sh [MIB_PER_ARRAY_DRAM]
set -e
here=$(cd "$(dirname "$0")" && pwd)
bin=${TMPDIR:-/tmp}/drumseg_stream
g++ -O3 -march=native -fopenmp -std=c++20 -o "$bin" "$here/stream.cpp"
dram=${1:-2048}
lscpu | grep -m1 'Model name' || true
for t in 1 2; do
  echo "DRAM  $(OMP_NUM_THREADS=$t OMP_PROC_BIND=spread "$bin" "$dram" 1 5)"
done
for t in 1 2; do
  echo "HOT41K  $(OMP_NUM_THREADS=$t OMP_PROC_BIND=spread "$bin" 6 300 5)"
done
for t in 1 2; do
  echo "HOT160K $(OMP_NUM_THREADS=$t OMP_PROC_BIND=spread "$bin" 22 100 5)"
done
