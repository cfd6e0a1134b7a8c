#!/usr/bin/env bash
# One shard of a qsplan bench per Slurm array task; see docs/bench.md ("Many machines").
#
#   sbatch --array=1-16 tools/bench/slurm_array.sh robots/narrow_passage.qs out/np \
#          --runs 10 --time 300 --sweep alpha=0.125:0.115:-0.005
#   # when every task has ended (e.g. sbatch --dependency=afterok:JOBID ...):
#   build/tools/qsplan bench --merge --out out/np-merged out/np-shard*
#
# Every task runs the same bench with --shard I/N, I its 1-based place in the array and N the
# array's size, into PREFIX-shardI. --resume makes a requeued or restarted task continue its shard
# instead of starting over. QSPLAN names the binary (default build/tools/qsplan).
#SBATCH --job-name=qsplan-bench
#SBATCH --cpus-per-task=8
#SBATCH --time=08:00:00
#SBATCH --requeue
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
if (($# < 2)); then
  echo "usage: sbatch --array=1-N $0 FILE.qs OUT_PREFIX [qsplan bench options...]" >&2
  exit 2
fi
file=$1
prefix=$2
shift 2
qsplan=${QSPLAN:-build/tools/qsplan}
: "${SLURM_ARRAY_TASK_ID:?run this with sbatch --array=1-N}"
first=${SLURM_ARRAY_TASK_MIN:-1}
last=${SLURM_ARRAY_TASK_MAX:-$SLURM_ARRAY_TASK_ID}
i=$((SLURM_ARRAY_TASK_ID - first + 1))
n=$((last - first + 1))
exec "$qsplan" bench "$file" "$@" --shard "$i/$n" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --out "$prefix-shard$i" --resume --no-progress
