#!/usr/bin/env bash
# treetops campaign slurm on a one-node Slurm cluster that this test configures
# and starts on this machine (munged, slurmctld and slurmd with configs, state
# and sockets in a temporary folder, loopback only) and stops at the end: a
# 20-case job array through sbatch; every case ok and equal to a local run.
# Skipped (a SKIP line saying why) only where the daemons cannot start.
# Prints PASS/FAIL lines. TT_BIN (default build/) holds treetops.
set -u
cd "$(dirname "$0")/../.."
BIN=${TT_BIN:-$PWD/build}
TT="$BIN/treetops"
T=$(mktemp -d "${TMPDIR:-/tmp}/campaign_slurm.XXXXXX")
chmod 755 "$T"
PIDS=()
cleanup() {
    [ -n "${JOB:-}" ] && scancel "$JOB" 2>/dev/null
    for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null; done
    wait 2>/dev/null
    rm -rf "$T"
}
trap cleanup EXIT
pass() { echo "PASS campaign_slurm/$1: $2"; }
fail() { echo "FAIL campaign_slurm/$1: $2"; }
skip() { echo "SKIP campaign_slurm: $1"; exit 0; }
check() { local name=$1 what=$2; shift 2; if "$@"; then pass "$name" "$what"; else fail "$name" "$what"; fi; }
for need in munged slurmctld slurmd sbatch squeue parallel; do
    command -v "$need" > /dev/null || { fail setup "$need is not installed (bash .ci/deps.sh installs slurm-wlm, munge and parallel)"; exit 0; }
done

# munge: its own key and socket
mkdir -p "$T/munge"
chmod 700 "$T/munge"
dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$T/munge/munge.key"
munged -F -f --key-file="$T/munge/munge.key" --socket="$T/munge/socket" --pid-file="$T/munge/pid" \
    --log-file="$T/munge/log" --seed-file="$T/munge/seed" 2> "$T/munged.err" &
PIDS+=($!)
for i in $(seq 1 50); do [ -S "$T/munge/socket" ] && break; sleep 0.1; done
[ -S "$T/munge/socket" ] || skip "munged did not start: $(tail -2 "$T/munged.err" "$T/munge/log" 2>/dev/null | tr '\n' ' ')"

node=$(hostname -s)
cpus=$(nproc)
base=$((40000 + $$ % 20000))
mkdir -p "$T/state" "$T/spool" "$T/log"
cat > "$T/slurm.conf" <<EOF
ClusterName=tttest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$base
SlurmdPort=$((base + 1))
SlurmUser=$(id -un)
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$T/munge/socket
CredType=cred/munge
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
SwitchType=switch/none
LaunchParameters=use_interactive_step
MaxArraySize=100000
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=tt Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$T/slurm.conf"
slurmctld -D -i -f "$T/slurm.conf" > "$T/slurmctld.err" 2>&1 &
PIDS+=($!)
slurmd -D -f "$T/slurm.conf" > "$T/slurmd.err" 2>&1 &
PIDS+=($!)
ready=0
for i in $(seq 1 100); do
    state=$(sinfo -h -n "$node" -o %t 2>/dev/null)
    case "$state" in idle*|mix*|alloc*) ready=1; break ;; esac
    sleep 0.2
done
[ $ready -eq 1 ] || skip "the one-node cluster did not come up (node state '${state:-none}'): $(tail -3 "$T/slurmctld.err" "$T/slurmd.err" "$T"/log/*.log 2>/dev/null | tr '\n' ' ' | cut -c1-600)"
pass setup "a one-node Slurm cluster on $node (127.0.0.1:$base) is up"

cp data/pendulum.dat "$T/pendulum.dat"
cat > "$T/mc.dat" <<'EOF'
INCLUDE pendulum.dat
CAMPAIGN 11          20
VARY    MASS        BODY        1           MASS        UNIFORM     0.8
+       1.2
VARY    Q0          HINIT       1/1         Q0          NORMAL      0.5
+       0.05
EOF
"$TT" campaign generate "$T/mc.dat" -o "$T/slurm" > /dev/null 2>&1
"$TT" campaign generate "$T/mc.dat" -o "$T/local" > /dev/null 2>&1
"$TT" campaign run "$T/local" --jobs 2 > /dev/null 2>&1
"$TT" campaign slurm "$T/slurm" --partition tt --time 5 --max-parallel 2 > "$T/script.err" 2>&1
check script "campaign slurm writes the job-array script" [ $? -eq 0 -a -f "$T/slurm/slurm.sh" ]
check script "#SBATCH --array=0-19%2" grep -qx '#SBATCH --array=0-19%2' "$T/slurm/slurm.sh"
check script "logs named %A_%a" grep -q "^#SBATCH --output=.*/logs/%A_%a.out" "$T/slurm/slurm.sh"
check script "SLURM_ARRAY_TASK_ID picks the case" grep -q -- '--case "$SLURM_ARRAY_TASK_ID"' "$T/slurm/slurm.sh"
"$TT" campaign slurm "$T/slurm" --partition tt --time 5 --max-parallel 2 --submit > "$T/submit.out" 2>&1
check submit "--submit runs sbatch (exit 0)" [ $? -eq 0 ]
JOB=$(sed -n 's/^Submitted batch job \([0-9]*\).*/\1/p' "$T/submit.out")
check submit "sbatch answered with a job id (${JOB:-none})" [ -n "$JOB" ]
for i in $(seq 1 600); do
    [ -z "$(squeue -h -j "$JOB" 2>/dev/null)" ] && break
    sleep 0.2
done
"$TT" campaign status "$T/slurm" > "$T/status.out" 2>&1
check run "status after the array: 20 ok" grep -q "20 runs: 20 ok, 0 physics failures, 0 infrastructure failures, 0 missing" "$T/status.out"
check run "one Slurm log per array task" [ "$(ls "$T/slurm/logs" | grep -c "^${JOB}_[0-9]*\.out$")" -eq 20 ]
same=1
for d in "$T"/local/runs/*; do cmp -s "$d/out/case.csv" "$T/slurm/runs/$(basename "$d")/out/case.csv" || same=0; done
check run "every case's .csv equals the local run's" [ $same -eq 1 ]
JOB=""
