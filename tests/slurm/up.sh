#!/usr/bin/env bash
# Starts a one-node Slurm cluster on this machine for development and tests:
# slurmctld and slurmd as root, without systemd or cgroups, on the loopback
# interface, with their configuration and state in a scratch folder
# ($SUSPLAB_SLURM_DIR, default /tmp/susplab-slurm). Installs slurm-wlm and
# munge from the Debian archive when they are missing. Idempotent: a running
# cluster is left as it is. `tests/slurm/down.sh` stops it.
set -euo pipefail
DIR="${SUSPLAB_SLURM_DIR:-/tmp/susplab-slurm}"
CONF="$DIR/slurm.conf"

if [ "$(id -u)" != 0 ]; then
  echo "slurm-up: must run as root (slurmd starts jobs as their users)" >&2
  exit 1
fi
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  echo "slurm-up: installing slurm-wlm and munge from the Debian archive" >&2
  [ -n "${SUSPLAB_APT_UPDATED:-}" ] || apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
fi

mkdir -p "$DIR"/state "$DIR"/spool "$DIR"/log /run/munge /etc/slurm
# munge: a key, and munged running.
if [ ! -s /etc/munge/munge.key ]; then
  dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key 2>/dev/null
fi
chmod 0400 /etc/munge/munge.key
if ! munge -n >/dev/null 2>&1; then
  chown -R root:root /etc/munge /run/munge /var/lib/munge /var/log/munge 2>/dev/null || true
  munged --force
  for _ in $(seq 50); do munge -n >/dev/null 2>&1 && break; sleep 0.1; done
fi

NODE="$(hostname -s)"
HW="$(slurmd -C | head -1)"          # NodeName=<host> CPUs=… RealMemory=…
CPUS="$(sed -n 's/.*CPUs=\([0-9]*\).*/\1/p' <<<"$HW")"
MEM="$(sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' <<<"$HW")"
cat >"$CONF" <<CONF
# One-node development cluster written by tests/slurm/up.sh.
ClusterName=susplab
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SlurmctldPort=6817
SlurmdPort=6818
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
# Fast turnaround: schedule at every submit and every job end, no batching
# of submissions, a 1 s main loop, and finished jobs kept an hour so
# \`scontrol show job\` still reports their state and exit code.
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0,sched_interval=1,sched_min_interval=0,bf_interval=1,default_queue_depth=10000
MessageTimeout=10
MinJobAge=3600
MaxJobCount=100000
KillWait=2
InactiveLimit=0
SlurmdTimeout=60
DefMemPerCPU=$((MEM / CPUS / 2))
NodeName=$NODE NodeAddr=127.0.0.1 NodeHostname=$NODE CPUs=$CPUS RealMemory=$MEM State=UNKNOWN
PartitionName=debug Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
CONF
# The client commands read /etc/slurm/slurm.conf unless SLURM_CONF is set.
ln -sf "$CONF" /etc/slurm/slurm.conf

alive() { [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }
alive "$DIR/slurmctld.pid" || slurmctld -f "$CONF"
alive "$DIR/slurmd.pid" || slurmd -f "$CONF"

for _ in $(seq 100); do
  state="$(sinfo -h -N -o %T 2>/dev/null | head -1 || true)"
  case "$state" in
    idle|mixed|allocated) echo "slurm-up: node $NODE $state ($CPUS CPUs, $MEM MB); config $CONF"; exit 0 ;;
    down*|drain*) scontrol update NodeName="$NODE" State=RESUME 2>/dev/null || true ;;
  esac
  sleep 0.2
done
echo "slurm-up: the node did not come up; see $DIR/log/slurmctld.log and $DIR/log/slurmd.log" >&2
exit 1
