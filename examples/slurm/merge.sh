#!/usr/bin/env bash
# Joins the shards sweep_array.sh wrote into OUT_DIR/merged.csv (with its statistics beside it,
# merged_stats.csv, and the plots), after the array:
#
#   sbatch --dependency=afterok:$jobid examples/slurm/merge.sh out/slurm
#
# Every shard_<i>of<N>.csv, i = 1..N, must be there (a task that failed shows here, not as a
# short table); `gimbalgen sweep --merge` refuses a run that is in two files and shards of
# other sweeps.
#SBATCH --job-name=gimbalgen-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:10:00
#SBATCH --output=gimbalgen-merge_%j.log
set -euo pipefail

out_dir=${1:-out/slurm}
gimbalgen=${GIMBALGEN:-gimbalgen}
shopt -s nullglob extglob
found=("$out_dir"/shard_+([0-9])of+([0-9]).csv) # the rows, not the _stats beside them
if [ ${#found[@]} -eq 0 ]; then
    echo "merge.sh: no shard_<i>of<N>.csv in $out_dir: did the array (sweep_array.sh) run?" >&2
    exit 1
fi
shards=${found[0]##*of}
shards=${shards%.csv}
files=()
for ((i = 1; i <= shards; i++)); do
    file="$out_dir/shard_${i}of${shards}.csv"
    if [ ! -f "$file" ]; then
        echo "merge.sh: $file is missing: task $i of $shards did not finish (see its log)" >&2
        exit 1
    fi
    files+=("$file")
done
if [ ${#found[@]} -ne "$shards" ]; then
    echo "merge.sh: $out_dir has shards of another split than $shards: keep one sweep's shards in it" >&2
    exit 1
fi
"$gimbalgen" sweep --merge "${files[@]}" -o "$out_dir/merged.csv"
