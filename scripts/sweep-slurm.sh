#!/usr/bin/env bash
#SBATCH --job-name=omnilrf-sweep
#SBATCH --output=omnilrf-sweep-%A_%a.out
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
# One slice of an omnilrf sweep per Slurm array task (README, "Sweeps"):
#
#   sbatch --array=0-3 scripts/sweep-slurm.sh SPEC OUT [omnilrf sweep options...]
#   omnilrf merge OUT          (once the array is done, e.g. sbatch --dependency=afterok:JOB ...)
#
# Array task i of an array of N runs `omnilrf sweep --spec SPEC --out OUT --shard i+1/N` with
# --threads = the task's CPUs (sbatch --cpus-per-task). Relative paths are relative to the
# folder sbatch was run from (Slurm starts the job there). OUT must be on a file system every
# node sees. Environment (sbatch passes the caller's): OMNILRF (the program; default: omnilrf on
# PATH), OMNILRF_DATA (the data folder for relative logs).
set -euo pipefail

if [ $# -lt 2 ] || [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "usage: sbatch --array=0-N-1 $0 SPEC OUT [omnilrf sweep options...]" >&2
  exit 2
fi
spec=$1 out=$2
shift 2
first=${SLURM_ARRAY_TASK_MIN:-0}
count=${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX - first + 1))}
slice=$((SLURM_ARRAY_TASK_ID - first + 1))
exec "${OMNILRF:-omnilrf}" sweep --spec "$spec" --out "$out" --shard "$slice/$count" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" "$@"
