#!/usr/bin/env bash
# The README's Slurm recipe for real (issue 8): brings up a one-node Slurm cluster on loopback in
# a scratch folder — munged with its own key, socket, pid and log; slurmctld and slurmd with a
# minimal slurm.conf written here — submits the README's job array command unchanged, waits for
# it, merges, compares the tables with an unsplit run, and shuts the cluster down.
#
#   tests/sweep/slurm_cluster_test.sh OMNILRF SOURCE_DIR SCRATCH
#
# Exit 77 (CTest SKIP_RETURN_CODE) when Slurm or munge is not installed. Runs as root (SlurmUser
# = root), as in the CI container.
set -euo pipefail

omnilrf=$1 source_dir=$2 scratch=$3
for tool in munged slurmctld slurmd sbatch squeue sinfo scontrol; do
  if ! command -v "$tool" >/dev/null 2>&1 && [ ! -x "/usr/sbin/$tool" ]; then
    echo "SKIP: $tool not found (install slurm-wlm and munge: scripts/install-deps.sh)"
    exit 77
  fi
done
export PATH="$PATH:/usr/sbin"
if [ "$(id -u)" -ne 0 ]; then
  echo "SKIP: the one-node cluster runs its daemons as root"
  exit 77
fi

rm -rf "$scratch"
mkdir -p "$scratch"/{munge,state,spool,log,run,work}
chmod 700 "$scratch/munge"
cd "$scratch"
started=$(date +%s)

pids=()
cleanup() {
  local status=$?
  if [ -n "${SLURM_CONF:-}" ]; then scancel --quiet --user=root 2>/dev/null || true; fi
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  if [ $status -ne 0 ]; then
    echo "--- logs (test failed with status $status) ---"
    tail -n 30 "$scratch"/log/*.log "$scratch"/work/omnilrf-sweep-*.out 2>/dev/null || true
  fi
  exit $status
}
trap cleanup EXIT

# munge: a fresh key and a daemon of our own.
dd if=/dev/urandom of=munge/munge.key bs=1024 count=1 status=none
chmod 400 munge/munge.key
munged --foreground --force --key-file="$scratch/munge/munge.key" \
  --socket="$scratch/munge/munge.sock" --pid-file="$scratch/munge/munged.pid" \
  --log-file="$scratch/log/munged.log" --seed-file="$scratch/munge/munged.seed" \
  >log/munged.stdout 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S munge/munge.sock ] && break; sleep 0.1; done
[ -S munge/munge.sock ] || { echo "munged did not start"; exit 1; }

# Ports of our own, away from a real cluster's 6817/6818.
base=$((20000 + $$ % 20000))
cpus=$(slurmd -C | sed -n 's/.*CPUs=\([0-9]*\).*/\1/p' | head -n 1)
memory=$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' | head -n 1)
cat >slurm.conf <<CONF
ClusterName=omnilrf-test
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$base
SlurmdPort=$((base + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$scratch/munge/munge.sock
StateSaveLocation=$scratch/state
SlurmdSpoolDir=$scratch/spool
SlurmctldPidFile=$scratch/run/slurmctld.pid
SlurmdPidFile=$scratch/run/slurmd.pid
SlurmctldLogFile=$scratch/log/slurmctld.log
SlurmdLogFile=$scratch/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
MailProg=/bin/true
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=localhost NodeAddr=127.0.0.1 CPUs=${cpus:-1} RealMemory=${memory:-1000} State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$scratch/slurm.conf"

slurmctld -D -c -i >log/slurmctld.stdout 2>&1 &
pids+=($!)
slurmd -D -N localhost >log/slurmd.stdout 2>&1 &
pids+=($!)
state=""
for _ in $(seq 120); do
  state=$(sinfo -h -n localhost -o %T 2>/dev/null || true)
  [ "$state" = "idle" ] && break
  sleep 0.5
done
[ "$state" = "idle" ] || { echo "the node did not come up (state '$state')"; exit 1; }
echo "cluster up after $(($(date +%s) - started)) s"

# The sweep: a simulated log, 3 swarm sizes x 2 seeds = 6 tasks; unsplit first.
export OMNILRF="$omnilrf" OMNILRF_DATA="$scratch/work/data"
cd work
"$omnilrf" simulate --scene ncslab --scans 7 --out data/sim >/dev/null
cat >spec.json <<'SPEC'
{"protocol": "basin", "logs": [{"file": "sim/scans.log", "stride": 2}],
 "solvers": ["pso[swarm_size=6,10,14,max_iterations=8]"], "seeds": "1-2", "max_pairs": 3}
SPEC
"$omnilrf" sweep --spec spec.json --out whole --threads 1 >whole.out

# The README's command, unchanged (run from a folder whose scripts/ is the project's).
ln -s "$source_dir/scripts" scripts
submitted=$(sbatch --array=0-3 scripts/sweep-slurm.sh spec.json out)
echo "$submitted"
job=$(echo "$submitted" | sed -n 's/^Submitted batch job \([0-9]*\)$/\1/p')
[ -n "$job" ] || { echo "sbatch did not submit"; exit 1; }
for _ in $(seq 600); do
  [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break
  sleep 0.5
done
[ -z "$(squeue -h -j "$job")" ] || { echo "job $job did not finish"; exit 1; }
states=$(scontrol -o show job "$job" | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | sort | uniq -c)
echo "array $job: $states"
if scontrol -o show job "$job" | grep -v -q "JobState=COMPLETED"; then
  echo "not every array task completed"
  exit 1
fi
ls omnilrf-sweep-"$job"_{0,1,2,3}.out >/dev/null

"$omnilrf" merge out
for file in sweep.json sweep.csv sweep-trials.csv sweep.md sweep-grid-average.png; do
  cmp "whole/$file" "out/$file"
done
echo "PASS: the Slurm job array's 4 slices merge to the unsplit tables;" \
  "$(($(date +%s) - started)) s in all"
