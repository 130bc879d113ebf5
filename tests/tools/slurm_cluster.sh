#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for the Slurm executor's test (test_slurm.cpp):
# munged, slurmctld and slurmd from Debian's munge and slurm-wlm packages, run as root, every
# file (key, socket, state, spool, logs, pid files) in DIR, the node on 127.0.0.1, ports
# ${SERVOFLOW_SLURM_PORT:-16817} and the next one (not Slurm's defaults, so a real cluster's
# daemons on this host are not disturbed). docs/experiments.md, "Slurm", says more.
#
#   slurm_cluster.sh start DIR   starts the daemons and waits (30 s at most) for the node to be
#                                idle; prints SLURM_CONF=DIR/slurm.conf. Exit 77 with the reason
#                                on stderr when the cluster cannot start here (the test skips).
#   slurm_cluster.sh stop DIR    stops the daemons by their pid files.
set -u
cmd=${1:-} dir=${2:-}
[ -n "$cmd" ] && [ -n "$dir" ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }
mkdir -p "$dir" && dir=$(cd "$dir" && pwd)
conf=$dir/slurm.conf

stop_pid_file() {  # stops the daemon whose pid the file holds, waits up to 10 s for it to go
  local f=$1 pid
  [ -f "$f" ] || return 0
  pid=$(cat "$f" 2>/dev/null)
  [ -n "$pid" ] && kill "$pid" 2>/dev/null || { rm -f "$f"; return 0; }
  for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  kill -0 "$pid" 2>/dev/null && kill -9 "$pid" 2>/dev/null
  rm -f "$f"
}

stop() {
  stop_pid_file "$dir/slurmd.pid"
  stop_pid_file "$dir/slurmctld.pid"
  stop_pid_file "$dir/munge/munged.pid"
}

cannot() {  # the reason, the logs' last lines, then exit 77
  echo "cannot start a Slurm cluster here: $1" >&2
  for log in "$dir/munge/munged.log" "$dir/slurmctld.log" "$dir/slurmd.log"; do
    [ -f "$log" ] && { echo "--- $log" >&2; tail -n 5 "$log" >&2; }
  done
  stop
  exit 77
}

if [ "$cmd" = stop ]; then stop; exit 0; fi
[ "$cmd" = start ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }

[ "$(id -u)" -eq 0 ] || cannot "slurmd and munged run as root here, and this is uid $(id -u)"
for b in munged munge slurmctld slurmd sbatch squeue sinfo scancel; do
  command -v "$b" >/dev/null 2>&1 || cannot "$b is not installed (tools/setup.sh installs munge and slurm-wlm)"
done

# The daemons keep every descriptor they inherit: close all but 0-2 (a caller's pipe left open in
# a daemon would never see its end).
for fd in /proc/$$/fd/*; do
  fd=${fd##*/}
  [ "$fd" -gt 2 ] && eval "exec $fd>&-" 2>/dev/null
done
stop  # leftovers of an earlier test that was killed
rm -rf "$dir/state" "$dir/spool" "$dir"/*.log "$dir/daemons.out"
mkdir -p "$dir/munge" "$dir/state" "$dir/spool"
chmod 755 "$dir" "$dir/munge"  # munged wants its socket's folder searchable by all
# A fresh key per cluster: nothing of the host's own munge setup is used.
head -c 1024 /dev/urandom > "$dir/munge/munge.key" && chmod 400 "$dir/munge/munge.key"
sock=$dir/munge/munge.sock
# The daemons' own output to a file: kept on our stderr, it would hold the caller's pipe open.
out=$dir/daemons.out
munged --force --socket="$sock" --key-file="$dir/munge/munge.key" --log-file="$dir/munge/munged.log" \
  --pid-file="$dir/munge/munged.pid" --seed-file="$dir/munge/munged.seed" </dev/null >"$out" 2>&1 ||
  cannot "munged did not start: $(cat "$out")"
munge -n --socket="$sock" | unmunge --socket="$sock" >/dev/null 2>&1 || cannot "munge cannot encode and decode a credential"

host=$(hostname -s)
port=${SERVOFLOW_SLURM_PORT:-16817}
cat > "$conf" <<EOF
# written by tests/tools/slurm_cluster.sh
ClusterName=servoflowtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
SlurmUser=root
SlurmdUser=root
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=servoflow Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$conf
slurmctld -f "$conf" </dev/null >>"$out" 2>&1 || cannot "slurmctld did not start: $(cat "$out")"
slurmd -f "$conf" </dev/null >>"$out" 2>&1 || cannot "slurmd did not start: $(cat "$out")"
for _ in $(seq 300); do
  [ "$(sinfo -h -n "$host" -o %T 2>/dev/null)" = idle ] && { echo "SLURM_CONF=$conf"; exit 0; }
  sleep 0.1
done
cannot "the node did not become idle within 30 s (sinfo: $(sinfo -h -o '%T' 2>&1))"
