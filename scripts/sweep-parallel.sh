#!/usr/bin/env bash
# Runs an omnilrf sweep in N slices with GNU parallel, then merges them (README, "Sweeps"):
#
#   scripts/sweep-parallel.sh SPEC OUT N [omnilrf sweep options...]
#
# Slice K of N is `omnilrf sweep --spec SPEC --out OUT --shard K/N --threads 1 ...`; GNU parallel
# runs as many slices at once as there are cores (or as $PARALLEL says: GNU parallel reads its own
# options from that variable, e.g. PARALLEL='-j 4' or PARALLEL='--sshlogin 2/host1,2/host2' with
# OUT on a shared file system). Then `omnilrf merge OUT` writes the tables of the whole sweep.
#
# Environment: OMNILRF (the program; default: omnilrf on PATH), OMNILRF_THREADS (threads per slice,
# default 1), OMNILRF_DATA (the data folder for relative logs).
set -euo pipefail

if [ $# -lt 3 ]; then
  echo "usage: $0 SPEC OUT N [omnilrf sweep options...]" >&2
  exit 2
fi
spec=$1 out=$2 slices=$3
shift 3
omnilrf=${OMNILRF:-omnilrf}
threads=${OMNILRF_THREADS:-1}

parallel --will-cite --halt now,fail=1 --line-buffer --quote \
  "$omnilrf" sweep --spec "$spec" --out "$out" --threads "$threads" --shard {}/"$slices" "$@" \
  ::: $(seq 1 "$slices")
"$omnilrf" merge "$out"
