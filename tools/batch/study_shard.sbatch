#!/bin/bash
# One shard of a hopper study as a task of a Slurm job array (docs/results.md, "Running a
# study"): task k of K runs the replica indices r with r mod K = k into a results file of its own,
# stops in time for the job's limit, and requeues itself until its shard is done. Submit the
# array and the merge with tools/batch/submit_study.sh, or by hand:
#
#   sbatch --array=0-15 tools/batch/study_shard.sbatch STUDY.yaml OUTDIR
#
# Environment: HOPPER (default: hopper on PATH, else ./build/hopper), HOPPER_THREADS (default:
# the task's CPUs), MARGIN (seconds kept free before the limit, default 300).
#SBATCH --job-name=hopper-study
#SBATCH --cpus-per-task=2
#SBATCH --time=04:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --signal=B:TERM@120
set -uo pipefail
study=${1:?usage: study_shard.sbatch STUDY.yaml OUTDIR}
outdir=${2:?usage: study_shard.sbatch STUDY.yaml OUTDIR}
hopper=${HOPPER:-$(command -v hopper || echo ./build/hopper)}
k=${SLURM_ARRAY_TASK_ID:?run as a task of a job array (sbatch --array=0-K-1)}
K=${SLURM_ARRAY_TASK_COUNT:?run as a task of a job array}
threads=${HOPPER_THREADS:-${SLURM_CPUS_PER_TASK:-1}}
margin=${MARGIN:-300}

# The job's time left, [D-]HH:MM:SS or MM:SS, in seconds.
left=$(squeue -h -j "${SLURM_JOB_ID}" -o %L)
seconds=$(echo "$left" | awk -F'[-:]' '{ n = NF; s = $n + 60 * $(n - 1); if (n >= 3) s += 3600 * $(n - 2);
                                          if (n == 4) s += 86400 * $1; print s }')
budget=$((seconds - margin))
if [ "$budget" -le 60 ]; then
    echo "only ${seconds} s left in this job: nothing started" >&2
    exit 1
fi
mkdir -p "$outdir"
out="$outdir/shard-$k-of-$K.h5"
# SIGTERM (the scheduler's warning, --signal) reaches hopper: it saves its replicas in flight
"$hopper" study "$study" --shard "$k/$K" --out "$out" --threads "$threads" --wall-time "$budget" \
    --progress-every 300 &
pid=$!
trap 'kill -TERM $pid 2>/dev/null' TERM
wait $pid; rc=$?
while kill -0 $pid 2>/dev/null; do wait $pid; rc=$?; done  # wait again after a trapped signal
if [ "$rc" -eq 4 ]; then  # suspended in time: this shard is not done, the next job continues it
    echo "shard $k/$K suspended; requeued" >&2
    scontrol requeue "${SLURM_ARRAY_JOB_ID}_${k}"
    exit 0
fi
exit "$rc"
