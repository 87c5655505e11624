#!/usr/bin/env bash
# libpointmatcher's ICP regression suite (icp_data/*.yaml) run by `robicp register` and, when its pmicp is
# built (PMICP), by libpointmatcher beside it: each config registers outdoor-cloud.00001 (reading) onto
# outdoor-cloud.00000 (reference) from the identity, is judged by libpointmatcher's criterion (criterion.py,
# pass below 5 %) against NAME.ref_trans, and prints one markdown row. Times are whole commands (loading,
# filtering, registering, writing), pinned to one core, the two programs interleaved, minimum of RUNS each.
# pmicp cannot be told not to write its three VTK files (ref, data_in, data_out): its time includes them.
#
# usage: bench/libpointmatcher/suite.sh            (from the repository root, after building robicp_cli)
# environment: ROBICP (build/robicp), DATA (../shared/data/libpointmatcher), PMICP (/work/peers/build/libpointmatcher/examples/pmicp;
#              skipped if absent), RUNS (5), CPU (1), CLOCK (wall, or cpu: user + system time, steadier on a
#              busy machine), CONFIGS (space-separated names; default: all)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
ROBICP=${ROBICP:-build/robicp}
DATA=${DATA:-../shared/data/libpointmatcher}
PMICP=${PMICP:-/work/peers/build/libpointmatcher/examples/pmicp}
RUNS=${RUNS:-5}
CPU=${CPU:-1}
CLOCK=${CLOCK:-wall}
suite=$DATA/icp_data
reference=$DATA/outdoor-cloud.00000.vtk
reading=$DATA/outdoor-cloud.00001.vtk
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
[[ -x $PMICP ]] || PMICP=""
taskset -cp "$CPU" $$ >/dev/null  # this shell and every command it starts on one core (no taskset start-up timed)

# Milliseconds of one pinned run of "$@" (wall, or user + system with CLOCK=cpu); its output goes to $tmp/out;
# returns its exit code.
timed() {
  local rc=0 t
  t=$({ TIMEFORMAT='%3R %3U %3S'; time "$@" >"$tmp/out" 2>&1; } 2>&1) || rc=$?
  awk -v clock="$CLOCK" '{ printf "%d\n", 1000 * (clock == "cpu" ? $2 + $3 : $1) + 0.5 }' <<<"$t" >"$tmp/ms"
  return $rc
}

min() { printf '%s\n' "$@" | sort -n | head -1; }

judge() {  # transform file -> "pass|FAIL error"
  local e
  e=$(python3 "$here/criterion.py" "$reading" "$1" "$2")
  awk -v e="$e" 'BEGIN { printf "%s %.4f", (e < 0.05 ? "pass" : "FAIL"), e }'
}

configs=${CONFIGS:-$(cd "$suite" && ls *.yaml | grep -v '^badIcpConfig_' | sed 's/\.yaml$//')}
echo "| config | robicp | relative error | robicp ms | libpointmatcher | its relative error | libpointmatcher ms | ratio |"
echo "|---|---|---|---|---|---|---|---|"
passed=0 total=0
for name in $configs; do
  config=$suite/$name.yaml
  total=$((total + 1))
  r_ms=() l_ms=() r_ok=1 l_ok=1
  for _ in $(seq "$RUNS"); do
    if timed "$ROBICP" register -r "$reference" -p "$reading" -c "$config" -o "$tmp/robicp.txt"; then
      r_ms+=("$(cat "$tmp/ms")")
    else
      r_ok=0 r_why=$(grep -m1 -iE 'error|fail' "$tmp/out" | sed -E 's/.*\.yaml:[0-9]+: //; s/; valid:.*//' | tr '|' '/')
    fi
    if [[ -n $PMICP ]]; then
      if timed "$PMICP" --config "$config" --isTransfoSaved 1 --output "$tmp/lpm" "$reference" "$reading"; then
        l_ms+=("$(cat "$tmp/ms")")
      else
        l_ok=0
      fi
    fi
    [[ $r_ok == 1 || -n $PMICP ]] || break  # a refused config: once is enough
  done
  if [[ $r_ok == 1 ]]; then
    read -r r_verdict r_err <<<"$(judge "$tmp/robicp.txt" "$suite/$name.ref_trans")"
    r_min=$(min "${r_ms[@]}")
  else
    r_verdict="error: ${r_why:-exit code}" r_err="-" r_min="-"
  fi
  [[ $r_verdict == pass ]] && passed=$((passed + 1))
  l_verdict="-" l_err="-" l_min="-" ratio="-"
  if [[ -n $PMICP && $l_ok == 1 ]]; then
    read -r l_verdict l_err <<<"$(judge "$tmp/lpm_icp_transfo.txt" "$suite/$name.ref_trans")"
    l_min=$(min "${l_ms[@]}")
    [[ $r_min != "-" ]] && ratio=$(awk -v a="$l_min" -v b="$r_min" 'BEGIN { printf "%.1f", a / (b > 0 ? b : 1) }')
  elif [[ -n $PMICP ]]; then
    l_verdict="error"
  fi
  echo "| $name | $r_verdict | $r_err | $r_min | $l_verdict | $l_err | $l_min | $ratio |"
done
echo
echo "robicp passes $passed of $total configs (libpointmatcher's criterion: relative error < 0.05)."
