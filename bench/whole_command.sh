#!/usr/bin/env bash
# The paper's Table II pipeline (robicp's default config, Cauchy MAD) as whole commands: `robicp register` on
# one and two threads against libpointmatcher's `pmicp` (built from its public sources: PMICP; skipped if
# absent) on the real pairs, from the identity. The commands run interleaved, one pinned core each (robicp -j2
# on two), minimum of RUNS; prints a markdown table with the ratios and the two-thread speed-up.
#
# usage: bench/whole_command.sh        (from the repository root, after building robicp_cli)
# environment: ROBICP (build/robicp), DATA (../shared/data/libpointmatcher), PMICP
#              (/work/peers/build/libpointmatcher/examples/pmicp), RUNS (7), CLOCK (wall, or cpu)
set -euo pipefail
ROBICP=${ROBICP:-build/robicp}
DATA=${DATA:-../shared/data/libpointmatcher}
PMICP=${PMICP:-/work/peers/build/libpointmatcher/examples/pmicp}
RUNS=${RUNS:-7}
CLOCK=${CLOCK:-wall}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
[[ -x $PMICP ]] || PMICP=""
# pmicp needs an inspector and a logger; robicp accepts them (libpointmatcher's names).
{ "$ROBICP" list --default-config; echo "inspector: NullInspector"; echo "logger: NullLogger"; } >"$tmp/config.yaml"

# Milliseconds of one run of "$@" on the cores $1 (wall, or user + system with CLOCK=cpu).
timed() {
  local cores=$1 t
  shift
  t=$({ TIMEFORMAT='%3R %3U %3S'; time taskset -c "$cores" "$@" >"$tmp/out" 2>&1; } 2>&1)
  awk -v clock="$CLOCK" '{ printf "%d\n", 1000 * (clock == "cpu" ? $2 + $3 : $1) + 0.5 }' <<<"$t"
}
min() { printf '%s\n' "$@" | sort -n | head -1; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / (b > 0 ? b : 1) }'; }

echo "| pair | libpointmatcher | robicp -j1 | its reported stages | ratio | robicp -j2 | two-thread speed-up |"
echo "|---|---:|---:|---:|---:|---:|---:|"
for pair in "outdoor outdoor-cloud.00000.vtk outdoor-cloud.00001.vtk" "indoor indoor-cloud_0.vtk indoor-cloud_1.vtk"; do
  read -r name ref reading <<<"$pair"
  one=() two=() lpm=() stages=()
  for _ in $(seq "$RUNS"); do
    one+=("$(timed 1 "$ROBICP" register -j 1 -c "$tmp/config.yaml" -r "$DATA/$ref" -p "$DATA/$reading")")
    stages+=("$(sed -n 's/.*, total \([0-9.]*\)$/\1/p' "$tmp/out")")
    two+=("$(timed 0,1 "$ROBICP" register -j 2 -c "$tmp/config.yaml" -r "$DATA/$ref" -p "$DATA/$reading")")
    [[ -n $PMICP ]] && lpm+=("$(timed 1 "$PMICP" --config "$tmp/config.yaml" --output "$tmp/lpm" "$DATA/$ref" "$DATA/$reading")")
  done
  r1=$(min "${one[@]}") r2=$(min "${two[@]}") st=$(min "${stages[@]}")
  l="-" lr="-"
  if [[ -n $PMICP ]]; then l=$(min "${lpm[@]}"); lr="$(ratio "$l" "$r1")x"; l="$l ms"; fi
  echo "| $name | $l | $r1 ms | $st ms | $lr | $r2 ms | $(ratio "$r1" "$r2")x |"
done
