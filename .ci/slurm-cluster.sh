#!/usr/bin/env bash
# A real single-node SLURM cluster on 127.0.0.1 (Debian's slurm-wlm 22.05 and munge), for the
# SLURM test and for trying workflow/profiles/slurm on one machine:
#
#   .ci/slurm-cluster.sh start STATE_DIR [CPUS]   munged, slurmctld and slurmd; waits until idle
#   .ci/slurm-cluster.sh stop STATE_DIR           stops the three daemons it started
#   .ci/slurm-cluster.sh env STATE_DIR            prints the `export SLURM_CONF=... PATH=...` of clients
#
# Everything runs from private directories, so the machine is left as it was found: the
# generated slurm.conf is STATE_DIR/slurm.conf, which every daemon (-f) and client (SLURM_CONF,
# which sbatch passes on to the jobs) reads; munged has its own key, socket, pid, seed and log in
# a directory of its own (created under /tmp, because munged runs as user munge and must reach
# it; its path is STATE_DIR/munge.dir), and slurm.conf points SLURM at that socket (AuthInfo).
# Nothing under /etc/slurm or /etc/munge is read, created or changed.
# One client cannot be reached that way: Snakemake's job-step plugin runs each rule with `srun`
# after dropping every SLURM_* variable but the allocation's identity, SLURM_CONF included, so
# STATE_DIR/bin holds an `srun` that sets SLURM_CONF and runs the real one; `env` puts it first
# on PATH (which the jobs inherit). On a real cluster the config sits where srun looks anyway.
#
# The cluster's owner is the process that ran `start` (its parent, or ARCBENCH_SLURM_OWNER): a
# later `start` stops a cluster of this script's whose owner has died (a test session killed
# before its teardown; the running one is named in /run/arcbench-slurm) and refuses one whose
# owner is alive. Needs root (slurmd runs jobs as their submitter, munged as user munge).
# CPUS (default: this machine's count) may exceed the cores: more concurrent jobs than cores
# is what a shared store sees on a real cluster.
set -euo pipefail

NODE=arcbench-node
REGISTRY=/run/arcbench-slurm/current

die() { echo "slurm-cluster: $*" >&2; exit 1; }

need_tools() {
  local missing=""
  for tool in munged mungekey slurmctld slurmd sbatch squeue scontrol; do
    command -v "$tool" >/dev/null || missing="$missing $tool"
  done
  [ -z "$missing" ] || die "missing:$missing; install with: sudo apt-get install -y munge slurmctld slurmd slurm-client"
  [ "$(id -u)" -eq 0 ] || die "must run as root (slurmd and munged need it)"
}

write_conf() {
  local state=$1 cpus=$2 socket=$3
  mkdir -p "$state/ctld" "$state/spool"
  cat >"$state/slurm.conf.tmp" <<CONF
# written by arcbench .ci/slurm-cluster.sh (state in $state)
ClusterName=arcbench
SlurmctldHost=localhost(127.0.0.1)
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
SlurmctldPort=${ARCBENCH_SLURMCTLD_PORT:-6817}
SlurmdPort=${ARCBENCH_SLURMD_PORT:-6818}
# no cgroups: one node in a container-like sandbox
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
# no accounting database: Snakemake's plugin polls squeue; finished jobs go to a text log
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$state/jobcomp.txt
MinJobAge=300
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SlurmdParameters=config_overrides
NodeName=$NODE NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$(( $(free -m | awk '/^Mem:/{print $2}') * 9 / 10 )) State=UNKNOWN
PartitionName=main Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
CONF
  mv "$state/slurm.conf.tmp" "$state/slurm.conf"
}

# munged with a key, socket and state of its own; prints the socket's path
start_munge() {
  local state=$1 dir
  dir=$(mktemp -d /tmp/arcbench-munge.XXXXXX)
  echo "$dir" >"$state/munge.dir"
  chown munge:munge "$dir"
  chmod 0711 "$dir"  # clients reach the socket; only munge lists or writes the directory
  mungekey --create --keyfile "$dir/munge.key" >/dev/null
  chown munge:munge "$dir/munge.key"
  chmod 0400 "$dir/munge.key"
  runuser -u munge -- munged --key-file="$dir/munge.key" --socket="$dir/munge.socket" \
    --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munged.seed" \
    || die "munged did not start (see $dir/munged.log)"
  cp "$dir/munged.pid" "$state/munged.pid"
  munge -n --socket="$dir/munge.socket" | unmunge --socket="$dir/munge.socket" >/dev/null \
    || die "munge does not authenticate (see $dir/munged.log)"
  echo "$dir/munge.socket"
}

# srun that finds this cluster's config whatever the caller dropped from its environment
write_srun() {
  local state=$1 real
  real=$(command -v srun) || die "missing: srun; install with: sudo apt-get install -y slurm-client"
  mkdir -p "$state/bin"
  printf '#!/bin/sh\nSLURM_CONF=%s exec %s "$@"\n' "$state/slurm.conf" "$real" >"$state/bin/srun"
  chmod 0755 "$state/bin/srun"
}

wait_idle() {
  local state=$1
  for _ in $(seq 1 60); do
    if sinfo -h -N -n "$NODE" -o %T 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then
      return 0
    fi
    sleep 0.5
  done
  die "node $NODE did not come up; see $state/slurmctld.log and $state/slurmd.log"
}

# A cluster this script started whose owner is gone is stopped; a live one is refused.
stop_if_orphaned() {
  local prev owner
  [ -s "$REGISTRY" ] || return 0
  prev=$(cat "$REGISTRY")
  owner=$(cat "$prev/owner" 2>/dev/null || true)
  if [ -n "$owner" ] && kill -0 "$owner" 2>/dev/null; then
    die "a cluster of this script is running (state in $prev, owner PID $owner); stop it first ($0 stop $prev)"
  fi
  echo "slurm-cluster: stopping an orphaned cluster (its owner, PID ${owner:-?}, is gone; state in $prev)" >&2
  stop "$prev"
}

start() {
  local state cpus socket
  state=$(realpath -m "$1")
  cpus=${2:-$(nproc)}
  need_tools
  stop_if_orphaned
  mkdir -p "$state" "$(dirname "$REGISTRY")"
  echo "${ARCBENCH_SLURM_OWNER:-$PPID}" >"$state/owner"
  socket=$(start_munge "$state")
  write_conf "$state" "$cpus" "$socket"
  echo "$state" >"$REGISTRY"
  write_srun "$state"
  export SLURM_CONF="$state/slurm.conf"
  scontrol ping 2>/dev/null | grep -q UP && die "a slurmctld already answers on this cluster's port"
  slurmctld -i -f "$SLURM_CONF"
  slurmd -N "$NODE" -f "$SLURM_CONF"
  wait_idle "$state"
  echo "slurm-cluster: up (node $NODE, $cpus CPUs, state in $state; export SLURM_CONF=$SLURM_CONF)"
}

stop() {
  local state pid dir
  state=$(realpath -m "$1")
  local pids=""
  for daemon in slurmd slurmctld munged; do  # all at once, then wait for each
    [ -s "$state/$daemon.pid" ] || continue
    pid=$(cat "$state/$daemon.pid")
    kill "$pid" 2>/dev/null && pids="$pids $pid"
    rm -f "$state/$daemon.pid"
  done
  for pid in $pids; do
    for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  done
  dir=$(cat "$state/munge.dir" 2>/dev/null || true)
  case "$dir" in /tmp/arcbench-munge.*) rm -rf "$dir" ;; esac
  if [ -s "$REGISTRY" ] && [ "$(cat "$REGISTRY")" = "$state" ]; then rm -f "$REGISTRY"; fi
}

case "${1:-}" in
  start) [ $# -ge 2 ] || die "usage: $0 start STATE_DIR [CPUS]"; start "$2" "${3:-}" ;;
  stop) [ $# -eq 2 ] || die "usage: $0 stop STATE_DIR"; stop "$2" ;;
  env) [ $# -eq 2 ] || die "usage: $0 env STATE_DIR"
       echo "export SLURM_CONF=$(realpath -m "$2")/slurm.conf PATH=$(realpath -m "$2")/bin:\$PATH" ;;
  *) die "usage: $0 start STATE_DIR [CPUS] | stop STATE_DIR | env STATE_DIR" ;;
esac
