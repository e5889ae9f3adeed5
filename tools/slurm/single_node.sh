#!/usr/bin/env bash
# A Slurm cluster of one node on this machine, for trying deploy/slurm/ (docs/reproduce.md,
# "On a cluster"): munged, slurmctld and slurmd as root, every file under one folder; then
# deploy/slurm/eval_noise.sh on a small protocol in N shards, checked against the same protocol
# run unsharded. Not part of CI. Needs Debian's slurm-wlm and munge, and root.
#   tools/slurm/single_node.sh BUILD_DIR [N]
set -euo pipefail
build="$(realpath "$1")" shards="${2:-2}"
source="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
pilesafe="$build/tools/pilesafe/pilesafe"
work="$(mktemp -d)"
node="$(hostname)"
mkdir -p "$work/spool" "$work/state" "$work/munge" "$work/out"
cat > "$work/slurm.conf" << CONF
ClusterName=pilesafe
SlurmctldHost=$node
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/munge.socket
SlurmctldPort=16817
SlurmdPort=16818
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
NodeName=$node CPUs=$(nproc) State=UNKNOWN
PartitionName=main Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
munged --socket="$work/munge/munge.socket" --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" \
  --seed-file="$work/munge/munge.seed" --force
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
stop() {
  scancel --quiet --user=root 2> /dev/null || true
  pkill -f -- "-f $SLURM_CONF" || true
  pkill -f -- "--socket=$work/munge/munge.socket" || true
}
trap 'stop; echo "the cluster files: $work" >&2' EXIT
for _ in $(seq 100); do sinfo -h -o %T 2> /dev/null | grep -qE "idle|mix" && break; sleep 0.2; done
sinfo

protocol=(--sizes 6 --piles 2 --seed 901 --kinds box mix --noise-t 0.01 --noise-r-deg 1 --policies pilesafe topmost)
start=$(date +%s)
merge=$("$source/deploy/slurm/eval_noise.sh" "$pilesafe" "$shards" "$work/out" "${protocol[@]}")
echo "merge job $merge"
while squeue -h -j "$merge" 2> /dev/null | grep -q .; do sleep 1; done
echo "on Slurm, $shards shards: $(($(date +%s) - start)) s"
"$pilesafe" eval noise "${protocol[@]}" -o "$work/alone.json" 2> /dev/null
python3 - "$work/out/noise.json" "$work/alone.json" << 'PY'
import json, sys
merged, alone = (json.load(open(p)) for p in sys.argv[1:])
key = lambda r: (r["objects"], r["kind"], r["seed"], r["noise_t"], r["policy"])
a = sorted(merged["runs"], key=key)
b = sorted(alone["runs"], key=key)
print(f"{len(a)} runs merged from the shards, {len(b)} unsharded")
assert [key(r) for r in a] == [key(r) for r in b], "the same runs"
# Everything but the decision times, which are measured and differ from run to run.
untimed = lambda r: {k: v for k, v in r["totals"].items() if not k.startswith("latenc")}
assert [untimed(r) for r in a] == [untimed(r) for r in b], "the same results"
print("the merged report equals the unsharded one, decision times aside")
PY
