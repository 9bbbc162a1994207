#!/usr/bin/env bash
# A single-node Slurm on this machine, all of its state in one folder:
#   local_slurm.sh start DIR   munged with a generated key, then slurmctld and
#                              slurmd from a generated DIR/slurm.conf; prints
#                              the SLURM_CONF to export for sbatch/squeue
#   local_slurm.sh stop DIR    stops the three daemons (by their pid files)
# The node is this machine as `slurmd -C` describes it; ports are picked free,
# so two of these can run side by side. Needs root (slurmd binds jobs to CPUs
# and runs them as their user) and Debian's slurm-wlm, slurm-client and munge.
set -euo pipefail

cmd=${1:?usage: local_slurm.sh start|stop DIR}
dir=${2:?usage: local_slurm.sh start|stop DIR}

log() { printf '[local_slurm] %s\n' "$*" >&2; }

# A TCP port nobody listens on, from a range above the usual services.
free_port() {
  local port
  for _ in $(seq 200); do
    port=$((20000 + RANDOM % 20000))
    if ! (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null; then
      echo "$port"
      return
    fi
  done
  log "no free port found"
  return 1
}

stop_daemon() {
  local pidfile=$1 pid
  [ -f "$pidfile" ] || return 0
  pid=$(cat "$pidfile")
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.2
    done
    kill -9 "$pid" 2>/dev/null || true
  fi
  rm -f "$pidfile"
}

# Waits until `what` succeeds, up to about 30 s.
wait_for() {
  local label=$1
  shift
  for _ in $(seq 150); do
    if "$@" >/dev/null 2>&1; then return 0; fi
    sleep 0.2
  done
  log "timed out waiting for $label"
  return 1
}

# Scheduling latency: a submitted job starts at the controller's next main
# scheduling pass (sched_interval, the shortest is 1 s). A job that ends
# frees its CPUs for the next one at once only when its node reports an
# epilog: without one, a job waiting for those CPUs (or for the ended job,
# --dependency=afterok) waits for the next pass too, up to 1 s after the end,
# so an Epilog that does nothing is configured.
write_conf() {
  local node_line ctld_port slurmd_port host
  # "NodeName=vm CPUs=2 ... RealMemory=24104": this machine as slurmd sees it,
  # renamed so that slurmd -N finds it whatever the host's name.
  node_line=$(slurmd -C | head -1 | sed 's/^NodeName=[^ ]*/NodeName=vlnode/')
  ctld_port=$(free_port)
  slurmd_port=$(free_port)
  host=$(hostname -s)
  cat >"$dir/slurm.conf" <<CONF
ClusterName=vl
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/ctld
SlurmdSpoolDir=$dir/slurmd
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/affinity
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=1
Epilog=/bin/true
MinJobAge=3600
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
$node_line NodeAddr=127.0.0.1 NodeHostname=$host State=UNKNOWN
PartitionName=vl Nodes=vlnode Default=YES MaxTime=INFINITE State=UP
CONF
}

start() {
  rm -rf "$dir"
  mkdir -p "$dir/munge" "$dir/ctld" "$dir/slurmd"
  chmod 700 "$dir/munge"
  mungekey --create --keyfile="$dir/munge/munge.key" --force
  chmod 400 "$dir/munge/munge.key"
  munged --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
    --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" \
    --seed-file="$dir/munge/munge.seed" --force
  wait_for munged munge --socket="$dir/munge/munge.socket" -n
  write_conf
  export SLURM_CONF=$dir/slurm.conf
  slurmctld -f "$SLURM_CONF"
  wait_for slurmctld scontrol ping
  slurmd -f "$SLURM_CONF" -N vlnode
  wait_for "node vlnode" sh -c "sinfo -h -n vlnode -o %T | grep -Eq '^(idle|mixed|allocated)'"
  log "single-node Slurm up in $dir"
  echo "$SLURM_CONF"
}

stop() {
  stop_daemon "$dir/slurmd.pid"
  stop_daemon "$dir/slurmctld.pid"
  stop_daemon "$dir/munged.pid"
  log "stopped the Slurm in $dir"
}

case "$cmd" in
  start) start ;;
  stop) stop ;;
  *)
    log "unknown command $cmd"
    exit 2
    ;;
esac
