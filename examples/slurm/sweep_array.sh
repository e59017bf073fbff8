#!/usr/bin/env bash
# One shard of a gimbalgen sweep per task of a Slurm job array; merge.sh joins them afterwards.
#
#   jobid=$(sbatch --parsable --array=1-8 examples/slurm/sweep_array.sh \
#       scenarios/balloon_step_monte_carlo.json out/slurm)
#   sbatch --dependency=afterok:$jobid examples/slurm/merge.sh out/slurm
#
# Task i of an array of N (ids MIN..MAX, contiguous: --array=1-8 or 0-7) runs
# `gimbalgen sweep SWEEP --shard i/N` (runs i-1, i-1+N, ...) on the task's CPUs and writes
# OUT_DIR/shard_<i>of<N>.csv; `gimbalgen sweep --merge` of the N files is byte for byte the
# file one `gimbalgen sweep SWEEP` writes. GIMBALGEN names the binary (default: gimbalgen on
# PATH; build it once with `cargo build --release -p gimbalgen`, into a folder every node sees).
#SBATCH --job-name=gimbalgen-sweep
#SBATCH --array=1-8
#SBATCH --cpus-per-task=4
#SBATCH --mem-per-cpu=1G
#SBATCH --time=01:00:00
#SBATCH --output=gimbalgen-sweep_%A_%a.log
set -euo pipefail

sweep=${1:?usage: sbatch --array=1-N sweep_array.sh SWEEP.json [OUT_DIR]}
out_dir=${2:-out/slurm}
gimbalgen=${GIMBALGEN:-gimbalgen}
: "${SLURM_ARRAY_TASK_ID:?not a task of a job array: submit with sbatch --array=1-N}"
first=${SLURM_ARRAY_TASK_MIN:?}
last=${SLURM_ARRAY_TASK_MAX:?}
shards=$((last - first + 1))
if [ "${SLURM_ARRAY_TASK_COUNT:-$shards}" -ne "$shards" ]; then
    echo "sweep_array.sh: the array ids must be contiguous (--array=1-N), not a step or a list" >&2
    exit 1
fi
shard=$((SLURM_ARRAY_TASK_ID - first + 1))
# the sweep's runs on this task's CPUs (rayon's pool), not on every core of the node
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
mkdir -p "$out_dir"
"$gimbalgen" sweep "$sweep" --shard "$shard/$shards" -o "$out_dir/shard_${shard}of${shards}.csv" \
    --no-plots
