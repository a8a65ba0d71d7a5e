#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, from Debian's slurm-wlm and munge (docs/baker.md,
# "A farm"): munged with its own key, slurmctld and slurmd on localhost, every file (key, socket,
# slurm.conf, state, spool, logs) in one folder, so nothing of the system's configuration is read
# or changed. Needs root (slurmd starts jobs as their user).
#
#   scripts/farm/slurm-local.sh start DIR   # prints "export SLURM_CONF=DIR/slurm.conf"; waits
#                                           # until the node is idle (fails with the reason)
#   scripts/farm/slurm-local.sh stop DIR    # stops the daemons started in DIR
#
# Clients (sbatch, squeue, scontrol) find the cluster through SLURM_CONF.
set -euo pipefail

die() {
  echo "slurm-local: $*" >&2
  exit 1
}

[ $# -eq 2 ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }
cmd=$1
dir=$(realpath -m "$2")

stop() {
  for pidfile in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munged.pid"; do
    [ -s "$pidfile" ] || continue
    pid=$(cat "$pidfile")
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
    rm -f "$pidfile"
  done
}

if [ "$cmd" = stop ]; then
  stop
  exit 0
fi
[ "$cmd" = start ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }

[ "$(id -u)" -eq 0 ] || die "must run as root (slurmd runs jobs as their user)"
for tool in munged slurmctld slurmd sbatch sinfo scontrol; do
  command -v "$tool" >/dev/null || die "$tool not found: install slurm-wlm and munge (scripts/install-deps.sh)"
done

mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
chmod 700 "$dir/munge"
# munge: its own key (1 KiB of random bytes, owner-only, as munged requires) and socket.
head -c 1024 /dev/urandom > "$dir/munge/munge.key"
chmod 400 "$dir/munge/munge.key"
socket="$dir/munge/munge.socket"
munged --force --key-file="$dir/munge/munge.key" --socket="$socket" \
  --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge/seed" ||
  die "munged did not start: $(tail -n 3 "$dir/munged.log" 2>/dev/null)"

# Ports from the folder's name, so that two clusters on one machine (two test runs) differ.
base=$(( 20000 + $(printf '%s' "$dir" | cksum | cut -d' ' -f1) % 20000 ))
host=$(hostname -s)
cpus=$(nproc)
mem=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2 ))
cat > "$dir/slurm.conf" <<CONF
ClusterName=meridian-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$base
SlurmdPort=$(( base + 1 ))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MinJobAge=600
SlurmdTimeout=60
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"

slurmctld -i ||
  { stop; die "slurmctld did not start: $(tail -n 5 "$dir/slurmctld.log" 2>/dev/null)"; }
slurmd ||
  { stop; die "slurmd did not start: $(tail -n 5 "$dir/slurmd.log" 2>/dev/null)"; }

# The node is usable when it reports idle (slurmd registered with slurmctld).
for _ in $(seq 120); do
  state=$(sinfo -h -n "$host" -o %t 2>/dev/null || true)
  if [ "$state" = idle ]; then
    echo "export SLURM_CONF=$SLURM_CONF"
    exit 0
  fi
  sleep 0.5
done
reason=$(scontrol show node "$host" 2>&1 | grep -o 'Reason=.*' || true)
logs=$(tail -n 3 "$dir/slurmctld.log" "$dir/slurmd.log" 2>/dev/null || true)
stop
die "the node did not become idle in 60 s (state '${state:-none}' $reason): $logs"
