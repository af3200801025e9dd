#!/bin/bash
# One shard of a vgpu-bench plan per Slurm array task.
#
#   sbatch --array=0-2 host/contrib/slurm/vgpu-array.sbatch OUT [host run options...]
#
# Task i runs `host run --partition (i+1)/N --out OUT --name shard-(i+1)-of-N ...`, N being the
# array's size. A task that was requeued or killed and submitted again finds its folder and
# resumes it (`host run --resume`), so no job runs twice. `submit.sh` adds the merge job.
#SBATCH --job-name=vgpu-bench
#SBATCH --output=vgpu-bench-%A_%a.out
# Timed suites need the machine to themselves: one task per node at a time.
#SBATCH --exclusive
set -euo pipefail
out=${1:?usage: sbatch --array=0-(N-1) vgpu-array.sbatch OUT [host run options...]}
shift
n=${SLURM_ARRAY_TASK_COUNT:?submit as an array job: sbatch --array=0-(N-1)}
k=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0} + 1))
host=${VGPU_HOST:-target/release/host}
dir="$out/shard-$k-of-$n"
mkdir -p "$out"
if [ -f "$dir/run.json" ]; then
    exec "$host" run --resume "$dir"
fi
exec "$host" run --partition "$k/$n" --out "$out" --name "shard-$k-of-$n" "$@"
