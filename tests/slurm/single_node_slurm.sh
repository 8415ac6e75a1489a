# A single-node Slurm for the tests of this folder, sourced by them: this host as controller and
# node, munge, no accounting, on ports of its own, its state under $work. Starts munged,
# slurmctld and slurmd and stops only those, by pid, when the sourcing script exits.
# Needs: work (a folder to use, emptied here), log and fail (reports and exits).
for c in munged slurmctld slurmd sbatch squeue scancel sinfo h5diff; do
  command -v "$c" >/dev/null || fail "$c not found: make test installs slurm-wlm, munge and hdf5-tools (.setup/deps.sh test)"
done
[ "$(id -u)" -eq 0 ] || fail "the single-node Slurm of this test runs its daemons as root (SlurmdUser=root)"

rm -rf "$work"
mkdir -p "$work/state" "$work/spool"
pids=()
stop_daemons() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
  done
}
trap stop_daemons EXIT

# Ports of our own, away from a real Slurm's 6817/6818.
base=$((20000 + $$ % 20000))
host=$(hostname -s)
cpus=$(nproc)
export SLURM_CONF="$work/slurm.conf"
cat >"$SLURM_CONF" <<EOF
ClusterName=drumsegtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$base
SlurmdPort=$((base + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge.socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
KillWait=30
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF

munged --force --socket="$work/munge.socket" --key-file=/etc/munge/munge.key --pid-file="$work/munged.pid" \
  --log-file="$work/munged.log" --seed-file="$work/munge.seed" || fail "munged did not start ($work/munged.log)"
pids+=("$(cat "$work/munged.pid")")
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
for _ in $(seq 50); do [ -s "$work/slurmctld.pid" ] && break; sleep 0.2; done
pids+=("$(cat "$work/slurmctld.pid")")
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for _ in $(seq 50); do [ -s "$work/slurmd.pid" ] && break; sleep 0.2; done
pids+=("$(cat "$work/slurmd.pid")")
for _ in $(seq 120); do sinfo -h -o %T 2>/dev/null | grep -q idle && break; sleep 0.5; done
sinfo -h -o %T | grep -q idle || fail "the node did not come up: $(sinfo 2>&1; tail -5 "$work/slurmd.log")"
log "single-node Slurm $(sinfo -V) up on $host ($cpus CPUs), daemons ${pids[*]}"

wait_queue_empty() {  # $1: seconds
  for _ in $(seq "$1"); do
    [ -z "$(squeue -h -o %i)" ] && return 0
    sleep 1
  done
  fail "jobs still queued after $1 s: $(squeue)"
}
