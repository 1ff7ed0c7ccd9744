#!/bin/bash
# Submits a hopper study to Slurm as K shards (a job array of tools/batch/study_shard.sbatch)
# and a merge that runs once every shard is done (docs/results.md, "Running a study"):
#
#   tools/batch/submit_study.sh STUDY.yaml OUTDIR K [sbatch options for the shards ...]
#
# The merged file is OUTDIR/<study name>.h5; tools/report reads it. SBATCH (default sbatch)
# names the submitting command.
set -euo pipefail
study=${1:?usage: submit_study.sh STUDY.yaml OUTDIR K [sbatch options]}
outdir=${2:?usage: submit_study.sh STUDY.yaml OUTDIR K [sbatch options]}
K=${3:?usage: submit_study.sh STUDY.yaml OUTDIR K [sbatch options]}
shift 3
sbatch=${SBATCH:-sbatch}
here=$(cd "$(dirname "$0")" && pwd)
hopper=${HOPPER:-$(command -v hopper || echo ./build/hopper)}
name=$(basename "$study" .yaml)
mkdir -p "$outdir"
array=$("$sbatch" --parsable --array="0-$((K - 1))" --output="$outdir/shard-%a.log" "$@" \
        "$here/study_shard.sbatch" "$study" "$outdir")
array=${array%%;*}
shards=()
for ((k = 0; k < K; k++)); do shards+=("$outdir/shard-$k-of-$K.h5"); done
merge=$("$sbatch" --parsable --dependency="afterok:$array" --job-name=hopper-merge --time=00:30:00 \
        --cpus-per-task=1 --output="$outdir/merge.log" \
        --wrap="$hopper merge --overwrite $outdir/$name.h5 ${shards[*]}")
echo "shards: job array $array ($K tasks); merge: job $merge, into $outdir/$name.h5"
