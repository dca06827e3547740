#!/bin/bash
# A single-node Slurm cluster on this machine, for the test that submits a campaign through the real
# sbatch: munged, slurmctld and slurmd on localhost, everything (key, sockets, state, logs, spool)
# in one folder, no system configuration read or changed.
#   local_slurm_cluster.sh start DIR CPUS   writes DIR/slurm.conf, starts the daemons, waits for the node
#   local_slurm_cluster.sh stop DIR         stops them (also after a failed start)
# Clients use it with SLURM_CONF=DIR/slurm.conf.
set -euo pipefail

command=${1:?usage: $0 start DIR CPUS | stop DIR}
dir=${2:?usage: $0 start DIR CPUS | stop DIR}

# Running and not a zombie waiting for its parent (PID 1 of a container may reap late).
running() {
    local pid=$1
    [[ -n "$pid" ]] && kill -0 "$pid" 2>/dev/null && [[ "$(awk '{print $3}' "/proc/$pid/stat" 2>/dev/null)" != Z ]]
}

stop() {
    for name in slurmd slurmctld munged; do
        if [[ -f "$dir/$name.pid" ]]; then
            pid=$(cat "$dir/$name.pid" 2>/dev/null || true)
            [[ -n "$pid" ]] && kill "$pid" 2>/dev/null || true
        fi
    done
    # Then wait for them (and their job steps) to be gone.
    for _ in $(seq 100); do
        alive=0
        for name in slurmd slurmctld munged; do
            pid=$(cat "$dir/$name.pid" 2>/dev/null || true)
            running "$pid" && alive=1
        done
        ((alive)) || return 0
        sleep 0.1
    done
    for name in slurmd slurmctld munged; do
        pid=$(cat "$dir/$name.pid" 2>/dev/null || true)
        running "$pid" && kill -9 "$pid" 2>/dev/null || true
    done
}

if [[ "$command" == stop ]]; then
    stop
    exit 0
fi
[[ "$command" == start ]] || { echo "usage: $0 start DIR CPUS | stop DIR" >&2; exit 2; }
cpus=${3:?usage: $0 start DIR CPUS}

for program in munged slurmctld slurmd sbatch scontrol; do
    command -v "$program" >/dev/null || [[ -x "/usr/sbin/$program" ]] ||
        { echo "$program is not installed (Debian packages slurm-wlm and munge)" >&2; exit 3; }
done
PATH=$PATH:/usr/sbin
user=$(id -un)
mkdir -p "$dir"/{munge,state,spool,logs}
chmod 0700 "$dir/munge"

# Ports free now: the daemons of a cluster already on this machine keep theirs.
free_port() {
    python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}
ctld_port=$(free_port)
slurmd_port=$(free_port)
while [[ "$slurmd_port" == "$ctld_port" ]]; do slurmd_port=$(free_port); done

dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
chmod 0400 "$dir/munge/munge.key"
munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
    --pid-file="$dir/munged.pid" --log-file="$dir/logs/munged.log" --seed-file="$dir/munge/munge.seed"

cat >"$dir/slurm.conf" <<EOF
ClusterName=mavrisk-local
SlurmctldHost=localhost(127.0.0.1)
SlurmUser=$user
SlurmdUser=$user
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/logs/slurmctld.log
SlurmdLogFile=$dir/logs/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
NodeName=mavrisk-node NodeHostname=$(hostname) NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=mavrisk-node Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$dir/slurm.conf
slurmctld -i
slurmd -N mavrisk-node
# The node is up when scontrol says it is idle (or already running something).
for _ in $(seq 300); do
    state=$(scontrol show node mavrisk-node 2>/dev/null | sed -n 's/.*State=\([A-Z+_]*\).*/\1/p' | head -1)
    case "$state" in
    IDLE* | MIXED* | ALLOCATED*) exit 0 ;;
    esac
    sleep 0.1
done
echo "the local Slurm node did not come up (state '${state:-none}'); logs in $dir/logs" >&2
exit 1
