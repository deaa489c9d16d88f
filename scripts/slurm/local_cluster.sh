#!/bin/bash
# A single-node Slurm "cluster" on this machine, for trying the sweep scripts and for the
# cluster test: munged, slurmctld and slurmd from Debian's packages (slurm-wlm, munge), all
# state in one folder, talking over 127.0.0.1 only. Needs root (slurmd runs jobs as their user).
#   bash scripts/slurm/local_cluster.sh start DIR    # prints "export SLURM_CONF=DIR/slurm.conf"
#   bash scripts/slurm/local_cluster.sh stop DIR     # stops the three daemons it started
# Works without systemd and without cgroups: processes are tracked through /proc
# (proctrack/linuxproc), tasks are not bound to cores (task/none), no accounting database
# (job completions go to DIR/jobcomp.txt), and the node offers `nproc` CPUs.
set -euo pipefail

usage() { echo "usage: bash scripts/slurm/local_cluster.sh start|stop DIR" >&2; exit 2; }
[ $# -eq 2 ] || usage
action=$1
dir=$2

stop() {
  local name pid
  for name in slurmd slurmctld munged; do
    if [ -f "$dir/$name.bgpid" ]; then
      pid=$(cat "$dir/$name.bgpid")
      if kill -0 "$pid" 2>/dev/null; then
        kill "$pid" 2>/dev/null || true
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
        kill -9 "$pid" 2>/dev/null || true
      fi
      rm -f "$dir/$name.bgpid"
    fi
  done
}

free_port() {  # a TCP port nobody listens on, from a range Slurm does not use by default
  local p
  for _ in $(seq 200); do
    p=$((20000 + RANDOM % 20000))
    if ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then echo "$p"; return; fi
  done
  echo "local_cluster: no free port found" >&2
  exit 1
}

wait_for() {  # wait_for SECONDS DESCRIPTION COMMAND...
  local seconds=$1 what=$2
  shift 2
  for _ in $(seq $((seconds * 5))); do
    if "$@" > /dev/null 2>&1; then return 0; fi
    sleep 0.2
  done
  echo "local_cluster: $what did not come up within $seconds s; logs in $dir:" >&2
  tail -n 20 "$dir"/*.log "$dir"/*.out >&2 2>/dev/null || true
  stop
  exit 1
}

case "$action" in
  stop) stop; exit 0 ;;
  start) ;;
  *) usage ;;
esac

for tool in munged munge slurmctld slurmd sbatch sinfo; do
  command -v "$tool" > /dev/null || {
    echo "local_cluster: $tool not found; install with: bash scripts/install_cluster_test_deps.sh" >&2
    exit 1
  }
done
[ "$(id -u)" -eq 0 ] || { echo "local_cluster: must run as root (slurmd)" >&2; exit 1; }

mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
# munged wants its socket folder reachable by everyone and not writable by others.
chmod 711 "$dir"
mkdir -p "$dir/state" "$dir/spool"
if [ ! -f "$dir/munge.key" ]; then
  dd if=/dev/urandom of="$dir/munge.key" bs=1024 count=1 2> /dev/null
  chmod 400 "$dir/munge.key"
fi
munged -F --key-file="$dir/munge.key" --socket="$dir/munge.socket" --pid-file="$dir/munged.pid" \
  --log-file="$dir/munged.log" --seed-file="$dir/munged.seed" > "$dir/munged.out" 2>&1 &
echo $! > "$dir/munged.bgpid"
wait_for 10 munged munge -n -S "$dir/munge.socket"

host=$(hostname -s)
cpus=$(nproc)
memory_mb=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2 ))
cat > "$dir/slurm.conf" <<CONF
# Written by scripts/slurm/local_cluster.sh: one node, state in $dir.
ClusterName=reefmaplocal
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/jobcomp.txt
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
MinJobAge=3600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory_mb State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$dir/slurm.conf
slurmctld -D -f "$SLURM_CONF" > "$dir/slurmctld.out" 2>&1 &
echo $! > "$dir/slurmctld.bgpid"
wait_for 30 slurmctld scontrol ping
slurmd -D -f "$SLURM_CONF" > "$dir/slurmd.out" 2>&1 &
echo $! > "$dir/slurmd.bgpid"
node_idle() { sinfo -h -N -o %t | grep -qx idle; }
wait_for 60 "slurmd (node idle)" node_idle
echo "export SLURM_CONF=$SLURM_CONF"
