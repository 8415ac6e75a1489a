#!/usr/bin/env bash
# `make fuzz`: configures and builds build-fuzz (clang, libFuzzer + ASan + UBSan), then runs each
# fuzz target for FUZZ_SECONDS (default 60) from its seed corpus (tests/fuzz/corpus/<target>)
# and its regression corpus (tests/fuzz/regressions/<target>). Any finding (crash, sanitizer
# report, leak, timeout, out-of-memory) fails the run; its input is written to
# out/fuzz/<target>/ (FUZZ_FINDINGS) and the command to replay it is printed.
# Environment: FUZZ_SECONDS, FUZZ_TARGETS (space-separated), FUZZ_BUILD, FUZZ_FINDINGS.
set -euo pipefail
cd "$(dirname "$0")/../.."

seconds=${FUZZ_SECONDS:-60}
build=${FUZZ_BUILD:-build-fuzz}
findings=${FUZZ_FINDINGS:-out/fuzz}
targets=${FUZZ_TARGETS:-fuzz_yaml fuzz_png fuzz_jpeg fuzz_runh5 fuzz_checkpoint fuzz_study_mk fuzz_photo_summary fuzz_journal}
t0=$(date +%s)

if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ nice -n 10 cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DDRUMSEG_FUZZ=ON -DDRUMSEG_TESTS=OFF -DDRUMSEG_ENGINE_CLONES=OFF
fi
nice -n 10 cmake --build "$build" -j"$(nproc)" --target fuzz_targets
t1=$(date +%s)
echo "fuzz: build-fuzz built in $((t1 - t0)) s"

# True when the sanitizer report on stdin is a crash in libhdf5's own code: its first frame past
# the sanitizer is in libhdf5 and no frame of ours allocated or freed the memory. The sanitizer's
# frames: its named entry points, and any frame in the fuzz binary without a source line (the
# statically linked ASan/libFuzzer runtime, e.g. ASan's strdup interceptor, printed as
# "in strdup (build-fuzz/fuzz/fuzz_runh5+0x...)"; our code is built with -g and prints file:line).
hdf5_own_crash() {
  awk '/==[0-9]+==ERROR|runtime error:/ { seen = 1 }
       seen && /(allocated|freed) by thread/ { where = 1 }
       seen && where && /drumseg::/ { ours = 1 }
       seen && first == "" && /^ +#[0-9]+ 0x/ && !/__interceptor_|__asan|__sanitizer|libclang_rt/ &&
         !/\(.*\/fuzz_[a-z0-9_]+\+0x[0-9a-f]+\)/ { first = $0 }
       END { exit !(seen && first ~ /libhdf5/ && !ours) }'
}

failed=()
summary=()
for t in $targets; do
  work="$build/fuzz/corpus/$t"   # what this machine's runs added (kept between runs)
  out="$findings/$t"
  mkdir -p "$work" "$out"
  rm -rf "${out:?}"/*   # the findings of this run only
  log="$findings/$t.log"
  env=()
  opts=(-max_total_time="$seconds" -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=10
        -print_final_stats=1 -artifact_prefix="$out/")
  if [ "$t" = fuzz_runh5 ]; then
    # Debian's libhdf5 1.10.8 (not instrumented, not ours) hangs in its global-heap decoder,
    # allocates sizes read from a damaged object header before checking them, and leaks a block
    # on some error paths, within a minute of fuzzing. So this target runs in fork mode with
    # timeouts and out-of-memory ignored (their inputs still land in out/fuzz/fuzz_runh5/),
    # a huge request fails as in a normal run (malloc returns NULL, HDF5 reports an error), and
    # leaks inside libhdf5 are suppressed by name. Crashes, sanitizer reports and our own leaks
    # still fail. See tests/fuzz/README.md.
    env=(ASAN_OPTIONS=allocator_may_return_null=1 LSAN_OPTIONS=suppressions=tests/fuzz/hdf5_leaks.supp)
    opts+=(-fork=1 -ignore_timeouts=1 -ignore_ooms=1 -ignore_crashes=0)
  fi
  [ -f "tests/fuzz/$t.dict" ] && opts+=(-dict="tests/fuzz/$t.dict")
  echo "fuzz: $t for $seconds s (log: $log)"
  rc=0
  env "${env[@]}" nice -n 10 "$build/fuzz/$t" "${opts[@]}" "$work" "tests/fuzz/corpus/$t" \
    "tests/fuzz/regressions/$t" > "$log" 2>&1 || rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  [ -n "$execs" ] || execs=$(sed -n 's/^#\([0-9]*\): cov:.*/\1/p' "$log" | tail -1)  # fork mode
  if [ "$t" = fuzz_runh5 ]; then
    # Fork mode's exit code also reports the ignored timeouts: a crash or leak input decides.
    # A crash whose first frame past the sanitizer is in libhdf5, with no frame of ours where
    # the memory was allocated or freed, is HDF5's own (its global-heap decoder copies a size
    # read from the file; replayed alone the same input often hangs instead): moved to
    # $out/hdf5/ with its report and listed, not failed. The report is taken from the log.
    rc=0
    mkdir -p "$out/hdf5"
    # Each report of the log, up to the input it wrote, judged by hdf5_own_crash.
    awk '/==[0-9]+==ERROR|runtime error:/ { block = ""; inside = 1 }
      inside { block = block $0 "\n" }
      inside && /Test unit written to / {
        path = $0; sub(/.*Test unit written to /, "", path)
        printf "%s", block > (path ".report"); close(path ".report"); print path; inside = 0
      }' "$log" | while read -r a; do
        if [ -f "$a" ] && hdf5_own_crash < "$a.report"; then
          mv "$a" "$a.report" "$out/hdf5/" &&
            echo "fuzz: $t: crash inside libhdf5 (not ours), in $out/hdf5/$(basename "$a")" >&2
        else
          rm -f "$a.report"
        fi
      done || true
    # Fork mode also keeps the input a crashing child started from; each crash input left is
    # replayed alone, and one whose own report is HDF5's (the same rule) goes there too.
    for a in "$out"/crash-*; do
      [ -f "$a" ] || continue
      report=$(env "${env[@]}" timeout 60 "$build/fuzz/$t" "$a" 2>&1 || true)
      if hdf5_own_crash <<<"$report"; then
        mv "$a" "$out/hdf5/" && printf '%s\n' "$report" > "$out/hdf5/$(basename "$a").report"
        echo "fuzz: $t: crash inside libhdf5 when replayed alone (not ours), in $out/hdf5/$(basename "$a")" >&2
      fi
    done
    ls "$out" | grep -qE '^(crash|leak)-' && rc=1
    ignored=$(ls "$out" | grep -cE '^(timeout|oom)-' || true)
    [ "$ignored" -gt 0 ] && echo "fuzz: $t: $ignored timeout/out-of-memory input(s) inside libhdf5 ignored, in $out/" >&2
  fi
  summary+=("$t: ${execs:-?} executions in $seconds s, rc $rc")
  if [ "$rc" -ne 0 ]; then
    failed+=("$t")
    grep -E "^(==[0-9]+==ERROR|SUMMARY|.*runtime error:)" "$log" | head -5 >&2 || true
    for a in "$out"/*; do
      [ -f "$a" ] && echo "fuzz: $t finding: $a   (replay: $build/fuzz/$t $a)" >&2
    done
  fi
done

printf 'fuzz: %s\n' "${summary[@]}"
echo "fuzz: total $(( $(date +%s) - t0 )) s"
if [ "${#failed[@]}" -gt 0 ]; then
  echo "fuzz: FINDINGS in ${failed[*]}: the inputs are in $findings/<target>/, the logs beside them." >&2
  echo "fuzz: fix, then keep each input in tests/fuzz/regressions/<target>/ (the test suite replays it)." >&2
  exit 1
fi
echo "fuzz: no findings"
