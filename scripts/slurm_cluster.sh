#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for testing the workflow's Slurm profile
# (docs/bids.md): munge and Slurm from Debian (slurm-wlm, munge), everything under one folder.
#
#   scripts/slurm_cluster.sh start DIR   # config, key, state and logs in DIR; prints the SLURM_CONF line
#   scripts/slurm_cluster.sh stop DIR    # stops the daemons this script started there
#   scripts/slurm_cluster.sh status DIR
#
# Then `export SLURM_CONF=DIR/slurm.conf` and sbatch/srun/squeue talk to it. Needs root (slurmd
# runs jobs as their user). Ports 17817/17818 unless LL_SLURMCTLD_PORT / LL_SLURMD_PORT say
# otherwise. Its own munged on a socket in DIR, so a system munge is neither used nor disturbed.
# Job accounting and job completion logging are off (no slurmdbd): sacct has nothing; squeue
# and scontrol know a job until MinJobAge after it ends.
set -euo pipefail

cmd="${1:-}"
dir="${2:-}"
if [ -z "$cmd" ] || [ -z "$dir" ]; then
  echo "usage: $0 start|stop|status DIR" >&2
  exit 2
fi

stop_pid() {  # the daemon whose pid this script wrote to $1
  local f="$1"
  [ -f "$f" ] || return 0
  local pid
  pid="$(cat "$f")"
  if kill -0 "$pid" 2>/dev/null; then
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  fi
  rm -f "$f"
}

case "$cmd" in
start)
  if [ "$(id -u)" -ne 0 ]; then echo "slurm_cluster.sh: must run as root (slurmd)" >&2; exit 77; fi
  for exe in munged mungekey slurmctld slurmd sinfo; do
    command -v "$exe" >/dev/null 2>&1 || { echo "slurm_cluster.sh: $exe not found (apt-get install slurm-wlm munge)" >&2; exit 77; }
  done
  mkdir -p "$dir"
  dir="$(cd "$dir" && pwd)"
  mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
  chmod 700 "$dir/munge"
  [ -f "$dir/munge/munge.key" ] || mungekey -c -k "$dir/munge/munge.key" >/dev/null
  chmod 600 "$dir/munge/munge.key"
  # --force: munged refuses to run as root and on a socket below the world-writable /tmp otherwise.
  munged --force --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed"
  cp "$dir/munge/munged.pid" "$dir/munged.pid"
  host="$(hostname -s)"
  cpus="$(nproc)"
  # This machine's memory less 1 GiB for the daemons and the system.
  mem_mb=$(( $(awk '/MemTotal/ {print int($2 / 1024)}' /proc/meminfo) - 1024 ))
  cat > "$dir/slurm.conf" <<EOF
ClusterName=layerlens
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmctldPort=${LL_SLURMCTLD_PORT:-17817}
SlurmdPort=${LL_SLURMD_PORT:-17818}
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.daemon.pid
SlurmdPidFile=$dir/slurmd.daemon.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
SlurmdTimeout=60
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=main Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld -D -i -f "$SLURM_CONF" > "$dir/slurmctld.out" 2>&1 &
  echo $! > "$dir/slurmctld.pid"
  slurmd -D -f "$SLURM_CONF" -N "$host" > "$dir/slurmd.out" 2>&1 &
  echo $! > "$dir/slurmd.pid"
  for _ in $(seq 120); do
    if sinfo -h -N -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then
      echo "export SLURM_CONF=$SLURM_CONF"
      exit 0
    fi
    sleep 0.5
  done
  echo "slurm_cluster.sh: the node did not come up in 60 s; logs in $dir" >&2
  tail -n 5 "$dir/slurmctld.log" "$dir/slurmd.log" "$dir/slurmctld.out" "$dir/slurmd.out" >&2 || true
  "$0" stop "$dir" || true
  exit 1
  ;;
stop)
  stop_pid "$dir/slurmd.pid"
  stop_pid "$dir/slurmctld.pid"
  stop_pid "$dir/munged.pid"
  ;;
status)
  SLURM_CONF="$dir/slurm.conf" sinfo
  ;;
*)
  echo "usage: $0 start|stop|status DIR" >&2
  exit 2
  ;;
esac
