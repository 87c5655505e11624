#!/usr/bin/env bash
# Fuzzes every file reader and the YAML config with libFuzzer (clang-14, ASan + UBSan, leak checks).
#   scripts/fuzz.sh [SECONDS_PER_TARGET]     (default 30)
# Builds build-fuzz/, assembles build-fuzz/corpus/<target> from fuzz/corpus/ (hand-made broken files),
# seeds written by robicp's own writers and ../shared/data, then runs each target in turn. Prints per target
# the executions, the coverage (libFuzzer's cov:) and the seconds; exits 1 if any target crashed, leaked or
# timed out (the input is kept in build-fuzz/artifacts/<target>/, the log in build-fuzz/logs/<target>.log).
# Environment: FUZZ_CXX (clang++-14), FUZZ_BUILD_JOBS (nproc), FUZZ_MAX_LEN (16384 bytes per input).
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET=${1:-30}
CXX=${FUZZ_CXX:-clang++-14}
JOBS=${FUZZ_BUILD_JOBS:-$(nproc)}
MAX_LEN=${FUZZ_MAX_LEN:-16384}
BUILD=build-fuzz
DATA=../shared/data
TARGETS=(ply pcd vtk csv kitti_bin xyz config)
SANITIZE="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"

cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DROBICP_BUILD_PYTHON=OFF -DCMAKE_CXX_COMPILER="$CXX" \
  -DCMAKE_CXX_FLAGS="$SANITIZE" -DROBICP_BUILD_FUZZ=ON \
  -DROBICP_BUILD_TESTS=OFF -DROBICP_BUILD_BENCH=OFF -DROBICP_BUILD_APPS=OFF >/dev/null
cmake --build "$BUILD" -j"$JOBS" --target fuzz_make_seeds "${TARGETS[@]/#/fuzz_}"

# Corpus: repo seeds + writer seeds + real scans, outside the source tree (libFuzzer adds to it).
rm -rf "$BUILD/corpus" "$BUILD/artifacts" "$BUILD/logs"
mkdir -p "$BUILD/logs"
for t in "${TARGETS[@]}"; do
  mkdir -p "$BUILD/corpus/$t" "$BUILD/artifacts/$t"
  if [ -d "fuzz/corpus/$t" ]; then cp fuzz/corpus/"$t"/* "$BUILD/corpus/$t/"; fi
done
"$BUILD/fuzz/fuzz_make_seeds" "$BUILD/corpus"
if [ -d "$DATA" ]; then
  find "$DATA" -name '*.vtk' -exec cp {} "$BUILD/corpus/vtk/" \;
  find "$DATA" -name '*.csv' -exec cp {} "$BUILD/corpus/csv/" \;
  find "$DATA" -name '*.csv' -exec cp {} "$BUILD/corpus/xyz/" \;  # whitespace-separated ones are XYZ too
  for ext in ply pcd; do find "$DATA" -name "*.$ext" -exec cp {} "$BUILD/corpus/$ext/" \;; done
  find "$DATA" -name '*.bin' -exec cp {} "$BUILD/corpus/kitti_bin/" \;
else
  echo "note: $DATA not found; fuzzing from the repository seeds only" >&2
fi

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:symbolize=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
failed=()
printf '%-10s %12s %8s %8s  %s\n' target executions cov seconds result
for t in "${TARGETS[@]}"; do
  log="$BUILD/logs/$t.log"
  start=$(date +%s.%N)
  rc=0
  "$BUILD/fuzz/fuzz_$t" -max_total_time="$SECONDS_PER_TARGET" -timeout=1 -rss_limit_mb=2048 -detect_leaks=1 \
    -max_len="$MAX_LEN" -print_final_stats=1 -artifact_prefix="$BUILD/artifacts/$t/" "$BUILD/corpus/$t" \
    >"$log" 2>&1 || rc=$?
  seconds=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
  execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || true)
  [ -n "$execs" ] || execs=$(grep -o '^#[0-9]*' "$log" | tail -1 | tr -d '#' || true)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || true)
  result=ok
  if [ "$rc" -ne 0 ]; then
    result="FAILED (rc $rc, see $log)"
    failed+=("$t")
  fi
  printf '%-10s %12s %8s %8.1f  %s\n' "$t" "${execs:-?}" "${cov:-?}" "$seconds" "$result"
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzzing found problems in: ${failed[*]}" >&2
  for t in "${failed[@]}"; do grep -m3 -E 'ERROR|SUMMARY|runtime error|Test unit written' "$BUILD/logs/$t.log" >&2 || true; done
  exit 1
fi
