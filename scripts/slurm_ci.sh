#!/usr/bin/env bash
# The study on a real Slurm: starts a one-node cluster on this machine (Debian's slurm-wlm + munge), submits the
# smoke study as an array of 4 shards with `robicp study slurm --submit`, kills one shard mid-run and resubmits it,
# checks that a merge missing a shard is refused naming it, merges, and checks that the merged rows equal a local
# run of the same plan bit for bit. Stops the daemons it started. Needs root (apt-get, munged, slurmd).
#   scripts/slurm_ci.sh [path/to/robicp]
set -euo pipefail
cd "$(dirname "$0")/.."
ROBICP=$(realpath "${1:-build/robicp}")
SUDO=""; [ "$(id -u)" = 0 ] || SUDO=sudo

pkgs=(slurm-wlm munge sqlite3)
missing=(); for p in "${pkgs[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

T=$(mktemp -d /tmp/robicp-slurm.XXXXXX)
echo "== slurm_ci in $T"
stop_daemons() {
  for pidfile in "$T/slurmd.pid" "$T/slurmctld.pid"; do
    [ -f "$pidfile" ] && $SUDO kill "$(cat "$pidfile")" 2>/dev/null || true
  done
  for _ in $(seq 20); do pgrep -x slurmctld >/dev/null || pgrep -x slurmd >/dev/null || break; sleep 0.5; done
  [ -n "${MUNGE_STARTED:-}" ] && [ -f /run/munge/munged.pid ] && $SUDO kill "$(cat /run/munge/munged.pid)" 2>/dev/null || true
}
fail() { echo "slurm_ci: FAIL: $*" >&2; for l in "$T"/*.log "$T"/study/logs/*.out; do [ -f "$l" ] && { echo "--- $l"; tail -20 "$l"; }; done; exit 1; }
trap stop_daemons EXIT

# munge: a key if missing, the daemon as the munge user.
if ! pgrep -x munged >/dev/null; then
  [ -f /etc/munge/munge.key ] || { $SUDO mungekey --create 2>/dev/null || $SUDO dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none; }
  $SUDO chown munge:munge /etc/munge/munge.key && $SUDO chmod 400 /etc/munge/munge.key
  $SUDO mkdir -p /run/munge && $SUDO chown munge:munge /run/munge
  $SUDO runuser -u munge -- /usr/sbin/munged --force
  MUNGE_STARTED=1
fi

HOST=$(hostname)
mkdir -p "$T/state" "$T/spool"
cat > "$T/slurm.conf" <<EOF
ClusterName=robicpci
SlurmctldHost=$HOST
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=ci Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$T/slurm.conf"
$SUDO env SLURM_CONF="$SLURM_CONF" slurmctld -f "$SLURM_CONF"
$SUDO env SLURM_CONF="$SLURM_CONF" slurmd -f "$SLURM_CONF"
for _ in $(seq 60); do sinfo -h -o %t 2>/dev/null | grep -q idle && break; sleep 1; done
sinfo -h -o %t | grep -q idle || fail "the node did not come up"
echo "== cluster up: $(sinfo -h -o '%P %D %t %c')"

# Wait until no task of job $1 is pending or running.
wait_job() { for _ in $(seq 900); do [ -z "$(squeue -h -j "$1" 2>/dev/null)" ] && return 0; sleep 1; done; fail "job $1 still queued after 15 min"; }

S="$T/study"; mkdir -p "$S"
"$ROBICP" study plan --preset smoke --shards 4 --out "$S/plan.yaml" | tail -2
job=$("$ROBICP" study slurm --plan "$S/plan.yaml" --cpus-per-task 1 --time 00:30:00 --submit | awk '/submitted job/ {print $3}')
[ -n "$job" ] || fail "no job id from study slurm --submit"
echo "== submitted array job $job"

# Kill shard 2 once it has committed some rows: it must come back as failed and resume when resubmitted.
for _ in $(seq 300); do
  n=$(sqlite3 "$S/plan.shard-2.db" "SELECT COUNT(*) FROM registrations" 2>/dev/null || echo 0)
  [ "${n:-0}" -gt 0 ] && break; sleep 0.5
done
scancel --signal=KILL "${job}_2" && echo "== killed shard 2 after $n rows"
wait_job "$job"
"$ROBICP" study status --plan "$S/plan.yaml"
"$ROBICP" study status --plan "$S/plan.yaml" | grep -E "^shard +2 .*incomplete" >/dev/null || fail "shard 2 should be incomplete"

# A merge without shard 2 is refused and names it.
if out=$("$ROBICP" study merge "$S"/plan.shard-{0,1,3}.db --out "$T/partial.db" 2>&1); then fail "merge without shard 2 succeeded"; fi
echo "$out" | grep -q "shard 2 of 4" || fail "merge error does not name shard 2: $out"
echo "== merge without shard 2 refused: $(echo "$out" | grep 'shard 2 of 4')"

job2=$("$ROBICP" study slurm --plan "$S/plan.yaml" --cpus-per-task 1 --resubmit-failed --submit | awk '/submitted job/ {print $3}')
[ -n "$job2" ] || fail "no job id from --resubmit-failed"
wait_job "$job2"
"$ROBICP" study status --plan "$S/plan.yaml" | tail -1

"$ROBICP" study merge "$S"/plan.shard-{0,1,2,3}.db --out "$T/merged.db"
"$ROBICP" study run --plan "$S/plan.yaml" --db "$T/local.db" --no-progress | tail -1

# Same ids, same initial and final transforms (stored with 17 digits: bit-exact), same iterations.
total=$(sqlite3 "$T/local.db" "SELECT COUNT(*) FROM registrations")
merged=$(sqlite3 "$T/merged.db" "SELECT COUNT(*) FROM registrations")
same=$(sqlite3 "$T/merged.db" "ATTACH '$T/local.db' AS l; SELECT COUNT(*) FROM registrations m JOIN l.registrations r
  USING (job_id) WHERE m.initial = r.initial AND m.final = r.final AND m.iterations = r.iterations AND m.status = r.status")
echo "== local rows $total, merged rows $merged, identical $same"
[ "$total" -gt 0 ] && [ "$total" = "$merged" ] && [ "$same" = "$total" ] || fail "merged rows differ from the local run"
echo "== slurm_ci passed"
stop_daemons   # before removing $T: the pid files are in it
trap - EXIT
rm -rf "$T"
