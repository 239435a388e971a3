#!/usr/bin/env bash
# A real single-node SLURM cluster on 127.0.0.1 (Debian's slurm-wlm 22.05 and munge), for the
# SLURM test and for trying workflow/profiles/slurm on one machine:
#
#   .ci/slurm-cluster.sh start STATE_DIR [CPUS]   munged, slurmctld and slurmd; waits until idle
#   .ci/slurm-cluster.sh stop STATE_DIR           stops the three daemons it started
#
# The cluster's owner is the process that ran `start` (its parent, or ARCBENCH_SLURM_OWNER): a
# later `start` stops a cluster of this script's whose owner has died (a test session killed
# before its teardown) and refuses one whose owner is alive.
# Needs root (slurmd runs jobs as their submitter, munged as user munge). Everything the cluster
# keeps (state, spool, logs, the job-completion log) lives in STATE_DIR; the one file outside it
# is /etc/slurm/slurm.conf, where slurmd insists on reading its config. That file is written only
# when it is absent or was written by this script, so a real cluster's config is never touched.
# CPUS (default: this machine's count) may exceed the cores: more concurrent jobs than cores
# is what a shared store sees on a real cluster.
set -euo pipefail

CONF=/etc/slurm/slurm.conf
MARK="# written by arcbench .ci/slurm-cluster.sh"
NODE=arcbench-node

die() { echo "slurm-cluster: $*" >&2; exit 1; }

need_tools() {
  local missing=""
  for tool in munged slurmctld slurmd sbatch squeue scontrol; do
    command -v "$tool" >/dev/null || missing="$missing $tool"
  done
  [ -z "$missing" ] || die "missing:$missing; install with: sudo apt-get install -y munge slurmctld slurmd slurm-client"
  [ "$(id -u)" -eq 0 ] || die "must run as root (slurmd and munged need it)"
}

write_conf() {
  local state=$1 cpus=$2
  if [ -e "$CONF" ] && ! grep -qF "$MARK" "$CONF"; then
    die "$CONF exists and was not written by this script; refusing to replace a real cluster's config"
  fi
  mkdir -p /etc/slurm "$state/ctld" "$state/spool"
  cat >"$CONF.tmp" <<EOF
$MARK (state in $state)
ClusterName=arcbench
SlurmctldHost=localhost(127.0.0.1)
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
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
EOF
  mv "$CONF.tmp" "$CONF"
}

start_munge() {
  local state=$1
  # munged runs as user munge; its socket directory must be world-readable (clients connect)
  install -d -o munge -g munge -m 0755 /run/munge
  install -d -o munge -g munge -m 0700 /etc/munge /var/lib/munge /var/log/munge
  [ -s /etc/munge/munge.key ] || mungekey --create --keyfile /etc/munge/munge.key
  chown munge:munge /etc/munge/munge.key
  chmod 0400 /etc/munge/munge.key
  if ! munge -n >/dev/null 2>&1; then
    runuser -u munge -- munged --pid-file=/run/munge/arcbench.pid
    cp /run/munge/arcbench.pid "$state/munged.pid"
  fi
  munge -n | unmunge >/dev/null || die "munge does not authenticate (see /var/log/munge/munged.log)"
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

# A cluster this script started whose owner (the process that ran `start`, e.g. a test session
# killed before its teardown) is gone is stopped; any other running cluster is left alone.
stop_if_orphaned() {
  local prev owner
  prev=$(sed -n "s|^$MARK (state in \(.*\))$|\1|p" "$CONF" | head -n 1)
  owner=$(cat "$prev/owner" 2>/dev/null || true)
  if [ -z "$prev" ] || [ -z "$owner" ] || kill -0 "$owner" 2>/dev/null; then
    die "a slurmctld already answers for $CONF; stop it first ($0 stop ITS_STATE_DIR)"
  fi
  echo "slurm-cluster: stopping an orphaned cluster (its owner, PID $owner, is gone; state in $prev)" >&2
  stop "$prev"
}

start() {
  local state cpus
  state=$(realpath -m "$1")
  cpus=${2:-$(nproc)}
  need_tools
  if [ -e "$CONF" ] && scontrol ping 2>/dev/null | grep -q UP; then
    stop_if_orphaned
  fi
  mkdir -p "$state"
  echo "${ARCBENCH_SLURM_OWNER:-$PPID}" >"$state/owner"
  write_conf "$state" "$cpus"
  start_munge "$state"
  slurmctld -i
  slurmd -N "$NODE"
  wait_idle "$state"
  echo "slurm-cluster: up (node $NODE, $cpus CPUs, state in $state)"
}

stop() {
  local state pid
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
  if [ -e "$CONF" ] && grep -qF "$MARK (state in $state)" "$CONF"; then rm -f "$CONF"; fi
}

case "${1:-}" in
  start) [ $# -ge 2 ] || die "usage: $0 start STATE_DIR [CPUS]"; start "$2" "${3:-}" ;;
  stop) [ $# -eq 2 ] || die "usage: $0 stop STATE_DIR"; stop "$2" ;;
  *) die "usage: $0 start STATE_DIR [CPUS] | stop STATE_DIR" ;;
esac
