#!/usr/bin/env bash
# A throw-away single-node Slurm cluster on localhost for tests: munged,
# slurmctld and slurmd (Debian packages munge and slurm-wlm) with their own
# key, configuration, sockets, ports and state under one directory, so no
# system service is touched. Source it, then:
#   slurm_cluster_start DIR   starts it; exports SLURM_CONF for the clients
#   slurm_cluster_stop        stops the three daemons started
# Ports: $SLURM_TEST_PORT (slurmctld, default 16817) and the next (slurmd).

slurm_cluster_start() {
  local dir="$1"
  local port="${SLURM_TEST_PORT:-16817}"
  SLURM_CLUSTER_DIR="$dir"
  mkdir -p "$dir/state" "$dir/spool" "$dir/munge" "$dir/log"
  chmod 700 "$dir/munge"
  # munged: a fresh 1 kB key, its socket in DIR (not /run/munge).
  head -c 1024 /dev/urandom >"$dir/munge/munge.key"
  chmod 600 "$dir/munge/munge.key"
  munged --force --key-file="$dir/munge/munge.key" \
    --socket="$dir/munge/munge.socket" --pid-file="$dir/munge/munged.pid" \
    --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munge.seed" ||
    return 1
  local cpus
  cpus="$(nproc)"
  cat >"$dir/slurm.conf" <<CONF
ClusterName=workbench-test
SlurmctldHost=localhost
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=$(id -un)
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool/%n
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
NodeName=testnode NodeHostname=$(hostname) NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=testnode Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
CONF
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld -f "$SLURM_CONF" -i -L "$dir/log/slurmctld.log" || return 1
  slurmd -f "$SLURM_CONF" -N testnode -L "$dir/log/slurmd.log" || return 1
  # Wait until the node takes jobs.
  local i state
  for i in $(seq 1 60); do
    state="$(sinfo -h -N -o '%t' 2>/dev/null | head -n 1)"
    case "$state" in idle*|mix*|alloc*) return 0 ;; esac
    sleep 0.5
  done
  echo "error: the test Slurm node did not come up (state '$state');" \
    "logs in $dir/log" >&2
  return 1
}

# Stops a daemon by the pid file it wrote, waiting up to 10 s.
slurm_cluster_kill() {
  local pid_file="$1" pid i
  [ -f "$pid_file" ] || return 0
  pid="$(cat "$pid_file")"
  kill "$pid" 2>/dev/null || return 0
  for i in $(seq 1 20); do
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.5
  done
  kill -9 "$pid" 2>/dev/null || true
}

slurm_cluster_stop() {
  local dir="${SLURM_CLUSTER_DIR:-}"
  [ -n "$dir" ] || return 0
  slurm_cluster_kill "$dir/slurmd.pid"
  slurm_cluster_kill "$dir/slurmctld.pid"
  slurm_cluster_kill "$dir/munge/munged.pid"
}
