#!/bin/bash
# Submits a vgpu-bench plan as an N-task Slurm job array and a merge job that runs once
# every task has finished (afterok): the merged run folder is OUT/merged.
#
#   host/contrib/slurm/submit.sh OUT N [host run options...]
#
# Prints the array's and the merge's job ids. VGPU_HOST names the host binary
# (default target/release/host, from the directory this is run in); extra sbatch options
# (a partition, --gres=gpu:1, a time limit) go in SBATCH_OPTIONS.
set -euo pipefail
out=${1:?usage: submit.sh OUT N [host run options...]}
n=${2:?usage: submit.sh OUT N [host run options...]}
shift 2
here=$(cd "$(dirname "$0")" && pwd)
host=${VGPU_HOST:-target/release/host}
export VGPU_HOST=$host
mkdir -p "$out"
# shellcheck disable=SC2086
array=$(sbatch --parsable ${SBATCH_OPTIONS:-} --array=0-$((n - 1)) \
    --output="$out/shard-%a.out" "$here/vgpu-array.sbatch" "$out" "$@")
shards=""
for k in $(seq 1 "$n"); do shards="$shards $out/shard-$k-of-$n"; done
# shellcheck disable=SC2086
merge=$(sbatch --parsable ${SBATCH_OPTIONS:-} --dependency=afterok:"${array%%;*}" \
    --job-name=vgpu-merge --output="$out/merge.out" \
    --wrap="$host merge $out/merged$shards")
echo "array ${array%%;*} merge ${merge%%;*}"
