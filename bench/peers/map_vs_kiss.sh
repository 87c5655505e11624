#!/usr/bin/env bash
# `robicp map` (its paper pipeline and its odometry preset) beside KISS-ICP's odometry (`kiss_map`,
# bench/peers/kiss; docs/peers.md) on the same sequences: each sequence on 1 and 2 threads, the tools interleaved
# (A, B, C, A, B, C, RUNS times each, pinned to cores 0 or 0-1), every trajectory scored by `robicp map-eval`. Prints a markdown table: ms per scan (median and
# 95th percentile of each run's scans, the smallest over the runs), the end-point and relative errors.
#
# usage: bench/peers/map_vs_kiss.sh SEQ...   (e.g. sim:route kitti:/data/kitti/00; from the repository root)
# environment: ROBICP (build/robicp), KISS (build/bench/peers/kiss_map), THREADS ("1 2"), RUNS (2),
#              SCANS (0: all), OUT (map-vs-kiss-out), KISS_ARGS (extra kiss_map options, e.g. "--max-range 100"),
#              TOOLS ("paper odometry kiss")
set -euo pipefail
ROBICP=${ROBICP:-build/robicp}
KISS=${KISS:-build/bench/peers/kiss_map}
THREADS=${THREADS:-1 2}
RUNS=${RUNS:-2}
SCANS=${SCANS:-0}
OUT=${OUT:-map-vs-kiss-out}
KISS_ARGS=${KISS_ARGS:-}
TOOLS=${TOOLS:-paper odometry kiss}
[[ $# -ge 1 ]] || { echo "usage: $0 SEQ..." >&2; exit 2; }
for tool in "$ROBICP" "$KISS"; do [[ -x $tool ]] || { echo "$0: no $tool (build it first)" >&2; exit 1; }; done

# "median p95" ms of one run's scans.csv: robicp's seconds column 5, kiss_map's ms column 2.
# The same indices as both tools' summary lines: n/2 and min(n-1, 95n/100), 0-based.
scan_ms() {
  local csv=$1 column=$2 scale=$3
  tail -n +2 "$csv" | cut -d, -f"$column" | sort -g |
    awk -v s="$scale" '{ v[NR - 1] = $1 * s } END { p = int(NR * 95 / 100); if (p > NR - 1) p = NR - 1;
                        printf "%.1f %.1f\n", v[int(NR / 2)], v[p] }'
}
min() { printf '%s\n' "$@" | sort -g | head -1; }

# One run of a tool into $dir; appends "median p95" to $dir.ms.
run_tool() {
  local tool=$1 seq=$2 threads=$3 dir=$4 cores=0
  [[ $threads -gt 1 ]] && cores=0-$((threads - 1))
  if [[ $tool != kiss ]]; then
    taskset -c "$cores" "$ROBICP" map --sequence "$seq" --preset "$tool" --scans "$SCANS" -j "$threads" --no-progress \
      --out "$dir" >"$dir.log" 2>&1
    scan_ms "$dir/scans.csv" 5 1000 >>"$dir.ms"
  else
    # shellcheck disable=SC2086
    taskset -c "$cores" "$KISS" --sequence "$seq" --scans "$SCANS" --threads "$threads" --out "$dir" $KISS_ARGS >"$dir.log" 2>&1
    scan_ms "$dir/scans.csv" 2 1 >>"$dir.ms"
  fi
}

# "end-point (m, %, deg) | relative (%, deg/m) | KITTI (%, deg/100 m)" from map-eval's two lines.
errors() {
  local eval
  eval=$("$ROBICP" map-eval "$1/trajectory.tum" "$1/ground_truth.tum")
  printf '%s | %s\n' \
    "$(head -1 <<<"$eval" | sed -E 's/.*end point ([^ ]+) m \(([^ ]+) %\), ([^ ]+) deg; relative error per [^:]+: ([^ ]+) %, ([^ ]+) deg\/m.*/\1 m (\2 %), \3 deg | \4 %, \5 deg\/m/')" \
    "$(tail -1 <<<"$eval" | sed -E 's/.*: ([^ ]+) % translation, [^(]+\(([^ ]+) deg\/100 m\).*/\1 %, \2 deg\/100 m/; s/.*n\/a.*/n\/a/')"
}
label() { case $1 in kiss) echo KISS-ICP ;; paper) echo "robicp (paper)" ;; *) echo "robicp ($1)" ;; esac; }

mkdir -p "$OUT"
echo "| sequence | tool | threads | ms/scan median | ms/scan p95 | end point | relative error per 10 m | KITTI |"
echo "|---|---|---:|---:|---:|---|---|---|"
for seq in "$@"; do
  name=$(printf '%s' "$seq" | tr -c 'A-Za-z0-9_.-' '_')
  for t in $THREADS; do
    for tool in $TOOLS; do rm -f "$OUT/$name-$tool-$t.ms"; done
    for ((r = 0; r < RUNS; r++)); do
      for tool in $TOOLS; do run_tool "$tool" "$seq" "$t" "$OUT/$name-$tool-$t"; done
    done
    for tool in $TOOLS; do
      dir="$OUT/$name-$tool-$t"
      med=$(min $(cut -d' ' -f1 "$dir.ms")) p95=$(min $(cut -d' ' -f2 "$dir.ms"))
      echo "| $seq | $(label "$tool") | $t | $med | $p95 | $(errors "$dir") |"
    done
  done
done
