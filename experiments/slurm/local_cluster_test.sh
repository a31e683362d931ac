#!/bin/bash
# End-to-end check of the Slurm path on this machine: starts a throwaway single-node Slurm
# cluster (Debian's slurm-wlm and munge; loopback only; every file in a temp dir), submits a small
# sweep with submit.sh (sbatch --array, then an afterok merge job), and checks the merged rows
# equal a local `biped sweep` of the same file (metrics bit for bit, wall time aside). The daemons
# are stopped and the temp dir removed on every exit path (logs are printed on failure).
#   experiments/slurm/local_cluster_test.sh [BIPED] [SWEEP_FILE] [N]
# Needs root (slurmd runs jobs as their user and manages them) and no systemd: the daemons run
# in the foreground of this script. Installs slurm-wlm and munge with apt-get when missing.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
biped=$(realpath "${1:-$root/build/bin/biped}")
sweep=$(realpath "${2:-$here/test_sweep.toml}")
n=${3:-3}
start=$(date +%s)

log() { echo "local_cluster_test: $*" >&2; }

if [ "$(id -u)" -ne 0 ]; then
  log "skipped: needs root to run slurmd (this is $(id -un))"
  exit 77
fi
missing=()
for tool in slurmctld slurmd sbatch munged; do command -v "$tool" >/dev/null || missing+=("$tool"); done
if ((${#missing[@]})); then
  log "installing slurm-wlm and munge (missing: ${missing[*]})"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null
fi

tmp=$(mktemp -d /tmp/biped-slurm.XXXXXX)
chmod 755 "$tmp"
pids=()
cleanup() {
  local rc=$?
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  if [ $rc -ne 0 ] && [ $rc -ne 77 ]; then
    for f in "$tmp"/log/*.log "$tmp"/out/logs/*.out; do
      [ -f "$f" ] && { echo "----- $f"; tail -n 30 "$f"; } >&2
    done
  fi
  [ -n "${KEEP_TMP:-}" ] && log "kept $tmp" || rm -rf "$tmp"
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
mkdir -p "$tmp"/{log,state,spool,munge,out}

# munge: a fresh key and socket of our own, so nothing of the machine's is used or changed.
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 711 "$tmp/munge"  # the socket must be reachable, the key not
chmod 400 "$tmp/munge/munge.key"
munged --foreground --force --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/munge.socket" \
  --pid-file="$tmp/munge/munged.pid" --seed-file="$tmp/munge/seed" --log-file="$tmp/log/munged.log" \
  >>"$tmp/log/munged.log" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$tmp/munge/munge.socket" ] && break; sleep 0.1; done
[ -S "$tmp/munge/munge.socket" ] || { log "munged did not start"; exit 1; }

# Ports picked per run so that two runs (or a real Slurm) do not collide.
port=$((20000 + RANDOM % 20000))
node=$(hostname -s)
cpus=$(nproc)
cat >"$tmp/slurm.conf" <<CONF
ClusterName=biped-local
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/munge.socket
CryptoType=crypto/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SwitchType=switch/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
ReturnToService=2
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
MinJobAge=300
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$tmp/slurm.conf

slurmctld -D -i -f "$SLURM_CONF" >"$tmp/log/slurmctld.stdout.log" 2>&1 &
pids+=($!)
slurmd -D -N "$node" -f "$SLURM_CONF" >"$tmp/log/slurmd.stdout.log" 2>&1 &
pids+=($!)
ready=0
for _ in $(seq 120); do
  if sinfo -h -N -o "%T" 2>/dev/null | grep -qE "^idle"; then ready=1; break; fi
  sleep 0.5
done
[ $ready -eq 1 ] || { log "the node did not become idle: $(sinfo -N 2>&1 | tail -n 2)"; exit 1; }
log "cluster up ($(sinfo -h -o '%P %D %T'))"

# BIPED: the binary under test (submit.sh defaults to the checkout's build/bin/biped, which may be
# another build, or none).
read -r array merge < <(BIPED="$biped" "$here/submit.sh" "$sweep" "$tmp/out" "$n")
log "submitted array job $array (shards 1-$n) and merge job $merge (afterok)"
for _ in $(seq 600); do
  [ -z "$(squeue -h -j "$array,$merge" 2>/dev/null)" ] && break
  sleep 0.5
done
[ -z "$(squeue -h -j "$array,$merge" 2>/dev/null)" ] || { log "jobs still queued after 300 s"; exit 1; }
[ -f "$tmp/out/results.jsonl" ] || { log "the merge job wrote no results.jsonl"; exit 1; }

"$biped" sweep "$sweep" --out "$tmp/local" --jobs 2 --quiet 2>/dev/null
/usr/bin/python3 - "$tmp/out/results.jsonl" "$tmp/local/results.jsonl" <<'PY'
import json, sys
def rows(path):
    out = {}
    for line in open(path):
        r = json.loads(line)
        r.pop("wall_time")
        out[r["id"]] = r
    return out
slurm, local = rows(sys.argv[1]), rows(sys.argv[2])
if slurm != local:
    print(f"local_cluster_test: FAILED: Slurm rows differ from the local run "
          f"({len(slurm)} vs {len(local)} rows)", file=sys.stderr)
    sys.exit(1)
print(f"local_cluster_test: Slurm and local results identical ({len(slurm)} runs)", file=sys.stderr)
PY
log "passed in $(($(date +%s) - start)) s"
