#!/usr/bin/env bash
# A throwaway single-node Slurm cluster (munged + slurmctld + slurmd, all as root) for CI.
#
#   bash .ci/slurm.sh install           # Debian's slurm-wlm and munge, if slurmctld is missing
#   bash .ci/slurm.sh start STATE_DIR   # key, configs, daemons; waits until the node is idle
#   bash .ci/slurm.sh stop STATE_DIR    # kills exactly the PIDs recorded by `start`
#
# Everything the cluster writes lives under STATE_DIR: the munge key, socket, seed, log and
# PID file; slurm.conf; slurmctld's state, slurmd's spool, both logs and PID files. Nothing
# in /etc is read or edited (the packages' own /etc/munge/munge.key is left alone and unused).
#
# How the clients find the cluster:
#   - Every Slurm command and daemon reads the configuration named by SLURM_CONF, so clients
#     need `export SLURM_CONF=STATE_DIR/slurm.conf` (`start` prints that line). Batch jobs are
#     submitted with the submitter's environment, so they see it too.
#   - munged listens on STATE_DIR/munge/munge.socket instead of /run/munge/munge.socket.2.
#     Slurm's auth/munge and cred/munge plugins do not look at any environment variable for
#     the socket; they take it from `AuthInfo=socket=PATH` in slurm.conf, which every Slurm
#     client (sbatch, srun, squeue, sinfo, scontrol) and daemon (slurmctld, slurmd,
#     slurmstepd) reads. So the non-default socket works for all of Slurm with no /etc edit.
#     Only munge's own command-line tools need `--socket` (`munge -n -S SOCK | unmunge -S SOCK`).
#
# The daemons run in their usual daemon mode (they fork and detach), so they outlive the
# shell that started them; each one writes its PID file under STATE_DIR/run, and `start`
# copies each PID to STATE_DIR/<daemon>.pid, which `stop` reads. `stop` never kills by name.
#
# Ports: SLURMCTLD_PORT (default 6817) and SLURMD_PORT (default 6818) from the environment,
# for a machine where another cluster already holds the defaults.
set -euo pipefail

# Debian puts the daemons in /usr/sbin, which a non-login root shell may not have on PATH.
export PATH="$PATH:/usr/sbin:/sbin"

DAEMONS=(munged slurmctld slurmd)

die() {
  echo "slurm.sh: $*" >&2
  exit 1
}

usage() {
  echo "usage: slurm.sh install | start STATE_DIR | stop STATE_DIR" >&2
  exit 2
}

cmd_install() {
  if command -v slurmctld >/dev/null && command -v slurmd >/dev/null \
    && command -v sbatch >/dev/null && command -v munged >/dev/null; then
    return 0
  fi
  export DEBIAN_FRONTEND=noninteractive
  local log
  log=$(mktemp)
  # A fresh machine has no package lists yet; an update is needed before the install.
  # Quiet unless it fails (then apt's whole output is shown).
  if ! { apt-get update -qq && apt-get install -y -qq --no-install-recommends slurm-wlm munge; } \
    >"$log" 2>&1; then
    cat "$log" >&2
    rm -f "$log"
    die "apt-get install slurm-wlm munge failed"
  fi
  rm -f "$log"
  command -v slurmctld >/dev/null || die "slurmctld still missing after apt-get install"
}

# Absolute path of an existing or new directory.
abs_dir() {
  mkdir -p "$1"
  (cd "$1" && pwd -P)
}

write_config() {
  local state="$1"
  local ctld_port="${SLURMCTLD_PORT:-6817}" slurmd_port="${SLURMD_PORT:-6818}"
  cat >"$state/slurm.conf" <<EOF
# Written by .ci/slurm.sh: a single-node cluster whose files all live in $state.
ClusterName=tractive-ci
SlurmctldHost=localhost
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
# Root runs the daemons and submits the jobs (CI runs as root).
SlurmUser=root
SlurmdUser=root

AuthType=auth/munge
CredType=cred/munge
# The munge socket of our own munged (see the header of .ci/slurm.sh).
AuthInfo=socket=$state/munge/munge.socket

StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/run/slurmctld.pid
SlurmdPidFile=$state/run/slurmd.pid
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# An empty SPANK stack, so the packages' /etc/slurm/plugstack.conf is not consulted.
PlugStackConfig=$state/plugstack.conf

# No cgroups: the machine may have none usable (containers, gVisor). Processes are tracked
# through /proc, and tasks are not confined.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
# slurmd still probes the MPI plugins at start-up: its log's "can not load PMIx library" errors
# are harmless (no job here uses MPI).
MpiDefault=none
SwitchType=switch/none

SchedulerType=sched/backfill
# Schedule on every event, at once: with the default batch_sched_delay (3 s) each wave of
# a short array waits for the next scheduling pass (a 4-task array of 1 s tasks on 2 CPUs
# took 6-7 s instead of 3.5-4 s).
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
SelectType=select/cons_tres
# Each CPU is a consumable resource: a 2-CPU node runs two 1-CPU array tasks at a time.
SelectTypeParameters=CR_CPU
# A node that was DOWN (e.g. slurmd restarted) comes back as soon as it registers.
ReturnToService=2
# Completed jobs stay visible to squeue/scontrol (and sbatch --wait) for 5 minutes.
MinJobAge=300
KillWait=5
InactiveLimit=0
Waittime=0

NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
  : >"$state/plugstack.conf"
  # Not read with the plugins above (no cgroup plugin is loaded); written so that a
  # slurmd which probes for it finds a harmless one in the same folder as slurm.conf.
  cat >"$state/cgroup.conf" <<EOF
# Written by .ci/slurm.sh: no cgroup confinement on this single-node CI cluster.
ConstrainCores=no
ConstrainRAMSpace=no
ConstrainDevices=no
EOF
}

diagnostics() {
  local state="$1"
  echo "---- slurm.sh diagnostics ($state) ----" >&2
  for d in "${DAEMONS[@]}"; do
    local pid=""
    [[ -s "$state/$d.pid" ]] && pid=$(<"$state/$d.pid")
    if [[ -n "$pid" ]] && kill -0 "$pid" 2>/dev/null; then
      echo "$d: running (pid $pid)" >&2
    else
      echo "$d: NOT running (recorded pid: ${pid:-none})" >&2
    fi
  done
  sinfo -N -l 2>&1 | sed 's/^/sinfo: /' >&2 || true
  sinfo -R 2>&1 | sed 's/^/sinfo -R: /' >&2 || true
  for log in "$state/munge/munged.log" "$state/log/slurmctld.log" "$state/log/slurmd.log"; do
    if [[ -f "$log" ]]; then
      echo "---- tail $log ----" >&2
      tail -n 30 "$log" >&2 || true
    fi
  done
}

# Waits (up to $3 seconds) for the daemon's own PID file, then records the PID as
# STATE_DIR/<name>.pid. Fails if the file never appears or the process is gone.
record_pid() {
  local state="$1" name="$2" timeout="$3" pidfile pid=""
  pidfile="$state/run/$name.pid"
  for ((i = 0; i < timeout * 10; i++)); do
    if [[ -s "$pidfile" ]]; then
      pid=$(tr -d '[:space:]' <"$pidfile")
      if [[ -n "$pid" ]] && kill -0 "$pid" 2>/dev/null; then
        echo "$pid" >"$state/$name.pid"
        return 0
      fi
    fi
    sleep 0.1
  done
  echo "slurm.sh: $name did not start (no live PID in $pidfile after ${timeout}s)" >&2
  diagnostics "$state"
  exit 1
}

# True while process $1 exists and is not a zombie (a detached daemon is reparented to
# whatever reaps orphans here, which may be slow to do so).
alive() {
  local st
  kill -0 "$1" 2>/dev/null || return 1
  st=$(awk '{print $3}' "/proc/$1/stat" 2>/dev/null) || return 1
  [[ -n "$st" && "$st" != Z ]]
}

# True when the recorded PID of daemon $2 is alive and really is that daemon.
is_ours() {
  local state="$1" name="$2" pid comm
  [[ -s "$state/$name.pid" ]] || return 1
  pid=$(<"$state/$name.pid")
  [[ "$pid" =~ ^[0-9]+$ ]] || return 1
  comm=$(cat "/proc/$pid/comm" 2>/dev/null) || return 1
  [[ "$comm" == "$name" ]] && alive "$pid"
}

cmd_start() {
  local state
  state=$(abs_dir "$1")
  for d in "${DAEMONS[@]}"; do
    if is_ours "$state" "$d"; then
      die "$d is already running from $state (pid $(<"$state/$d.pid")); stop it first"
    fi
  done
  # munged refuses a key, socket or log folder that others may write to, and warns about a
  # socket folder that others cannot enter (clients of other users could not connect).
  chmod 755 "$state"
  mkdir -p "$state/munge" "$state/ctld" "$state/spool" "$state/log" "$state/run"
  chmod 755 "$state/munge"
  # PID files left by an earlier run of this STATE_DIR (the daemons are not running: checked
  # above) must not be mistaken for the new daemons'.
  rm -f "$state"/run/*.pid

  local key="$state/munge/munge.key"
  if [[ ! -s "$key" ]]; then
    (umask 077 && head -c 1024 /dev/urandom >"$key")
  fi
  chmod 400 "$key"
  write_config "$state"
  export SLURM_CONF="$state/slurm.conf"

  local sock="$state/munge/munge.socket"
  # --force: start even if a stale socket from an earlier run of this STATE_DIR is left.
  munged --force \
    --key-file="$key" \
    --socket="$sock" \
    --pid-file="$state/run/munged.pid" \
    --log-file="$state/munge/munged.log" \
    --seed-file="$state/munge/munged.seed"
  record_pid "$state" munged 10
  if ! munge -n -S "$sock" | unmunge -S "$sock" >/dev/null; then
    echo "slurm.sh: munge credential round trip failed on $sock" >&2
    diagnostics "$state"
    exit 1
  fi

  # Both daemons fork and detach; SLURM_CONF (exported above) names their configuration.
  slurmctld
  record_pid "$state" slurmctld 20
  # -N: this host is "localhost" in slurm.conf whatever its hostname is.
  slurmd -N localhost
  record_pid "$state" slurmd 20

  local node_state=""
  for ((i = 0; i < 60; i++)); do
    node_state=$(sinfo -h -n localhost -o '%T' 2>/dev/null || true)
    if [[ "$node_state" == "idle" ]]; then
      echo "slurm.sh: cluster up after ${i}s (munged $(<"$state/munged.pid"), slurmctld $(<"$state/slurmctld.pid"), slurmd $(<"$state/slurmd.pid"))"
      echo "export SLURM_CONF=$SLURM_CONF"
      return 0
    fi
    for d in "${DAEMONS[@]}"; do
      if ! is_ours "$state" "$d"; then
        echo "slurm.sh: $d exited during start-up" >&2
        diagnostics "$state"
        exit 1
      fi
    done
    sleep 1
  done
  echo "slurm.sh: node not idle after 60s (state: '${node_state:-none}')" >&2
  diagnostics "$state"
  exit 1
}

cmd_stop() {
  local state="$1"
  [[ -d "$state" ]] || die "no such state folder: $state"
  # Jobs still running would leave their slurmstepd behind: cancel this cluster's jobs
  # (by job id, through its own controller) and give them a moment to end.
  if is_ours "$state" slurmctld && [[ -f "$state/slurm.conf" ]]; then
    export SLURM_CONF="$state/slurm.conf"
    local jobs
    jobs=$(squeue -h -o '%A' 2>/dev/null || true)
    if [[ -n "$jobs" ]]; then
      # shellcheck disable=SC2086 # one word per job id
      scancel $jobs 2>/dev/null || true
      for ((i = 0; i < 50; i++)); do
        [[ -z "$(squeue -h -o '%A' 2>/dev/null || true)" ]] && break
        sleep 0.2
      done
    fi
  fi
  local pids=() names=() status=0
  # slurmd first (it may still have job steps to reap), munged last (the others use it).
  for d in slurmd slurmctld munged; do
    if is_ours "$state" "$d"; then
      local pid
      pid=$(<"$state/$d.pid")
      kill -TERM "$pid" 2>/dev/null || true
      pids+=("$pid")
      names+=("$d")
    fi
    rm -f "$state/$d.pid"
  done
  # Wait up to 30 s for each to exit, then SIGKILL the stragglers (same PIDs only).
  local deadline=$((SECONDS + 30))
  for idx in "${!pids[@]}"; do
    local pid="${pids[$idx]}"
    while alive "$pid" && ((SECONDS < deadline)); do
      sleep 0.2
    done
    if alive "$pid"; then
      echo "slurm.sh: ${names[$idx]} (pid $pid) ignored SIGTERM; sending SIGKILL" >&2
      kill -KILL "$pid" 2>/dev/null || true
      for ((i = 0; i < 50; i++)); do
        alive "$pid" || break
        sleep 0.1
      done
      if alive "$pid"; then
        echo "slurm.sh: ${names[$idx]} (pid $pid) still alive after SIGKILL" >&2
        status=1
      fi
    fi
  done
  if ((status)); then
    return 1
  elif ((${#pids[@]})); then
    echo "slurm.sh: stopped ${names[*]}"
  else
    echo "slurm.sh: nothing running from $state"
  fi
}

[[ $# -ge 1 ]] || usage
case "$1" in
  install)
    [[ $# -eq 1 ]] || usage
    cmd_install
    ;;
  start)
    [[ $# -eq 2 ]] || usage
    cmd_start "$2"
    ;;
  stop)
    [[ $# -eq 2 ]] || usage
    cmd_stop "$2"
    ;;
  *) usage ;;
esac
