#!/usr/bin/env bash
# Runs COMMAND against a private single-node Slurm on localhost, then stops it:
#   scripts/slurm-local.sh WORKDIR COMMAND [ARGS...]
# WORKDIR (created; it must not exist) holds everything: a private munged (its own socket, key, pid,
# log and seed files), a slurm.conf with non-default ports and the node at 127.0.0.1, the daemons'
# state, logs and pid files. slurmctld and slurmd run in the foreground (-D) with SLURM_CONF set; the
# script waits until sinfo says the node is idle, runs COMMAND with SLURM_CONF exported (so sbatch,
# squeue and sinfo talk to this cluster), and stops munged, slurmctld and slurmd by their PIDs at the
# end, whatever happens. Needs root (SlurmUser=root) and Debian's slurm-wlm and munge.
# On a real cluster none of this is needed: submit scripts/slurm-sweep.sbatch with sbatch there.
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 WORKDIR COMMAND [ARGS...]" >&2; exit 2; }
[ ! -e "$1" ] || { echo "slurm-local: $1 exists; give a new folder" >&2; exit 2; }
mkdir -p "$1"
work=$(realpath "$1")
shift
mkdir -p "$work/munge" "$work/state" "$work/spool" "$work/log"
chmod 711 "$work/munge"
pids=()
stop() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null || true
  done
}
trap stop EXIT

sock="$work/munge/munge.socket"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
munged --foreground --force --socket="$sock" --key-file="$work/munge/munge.key" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" \
  --seed-file="$work/munge/munged.seed" 2>> "$work/munge/munged.log" &
pids+=($!)
for _ in $(seq 100); do [ -S "$sock" ] && break; sleep 0.1; done
[ -S "$sock" ] || { echo "slurm-local: munged did not start (see $work/munge/munged.log)" >&2; exit 1; }

host=$(hostname -s)
cpus=$(nproc)
free_mb=$(awk '/MemAvailable/ {print int($2 / 1024)}' /proc/meminfo)
mem=$(( free_mb / 2 < 4096 ? free_mb / 2 : 4096 ))
base=$(( 20000 + RANDOM % 20000 ))
cat > "$work/slurm.conf" <<CONF
ClusterName=mtpsimlocal
SlurmctldHost=${host}(127.0.0.1)
SlurmctldPort=${base}
SlurmdPort=$(( base + 1 ))
AuthType=auth/munge
AuthInfo=socket=${sock}
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=${work}/state
SlurmdSpoolDir=${work}/spool
SlurmctldPidFile=${work}/slurmctld.pid
SlurmdPidFile=${work}/slurmd.pid
SlurmctldLogFile=${work}/log/slurmctld.log
SlurmdLogFile=${work}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
NodeName=${host} NodeAddr=127.0.0.1 CPUs=${cpus} RealMemory=${mem} State=UNKNOWN
PartitionName=local Nodes=${host} Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
slurmctld -D -f "$SLURM_CONF" > "$work/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" > "$work/log/slurmd.out" 2>&1 &
pids+=($!)
echo "${pids[@]}" > "$work/daemons.pid"  # munged, slurmctld, slurmd: stopped by these at the end
for _ in $(seq 300); do
  state=$(sinfo -h -o %T 2>/dev/null || true)
  [ "$state" = "idle" ] && break
  sleep 0.2
done
if [ "${state:-}" != "idle" ]; then
  echo "slurm-local: the node is not idle (sinfo: '${state:-}'); logs in $work/log" >&2
  tail -5 "$work/log/slurmctld.log" "$work/log/slurmd.log" >&2 || true
  exit 1
fi
"$@"
