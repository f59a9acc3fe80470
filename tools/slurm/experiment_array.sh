#!/usr/bin/env bash
# One task of a Slurm job array: shard $SLURM_ARRAY_TASK_ID of N of an
# experiment, into OUT/shard-$SLURM_ARRAY_TASK_ID (docs/experiments.md,
# "Slurm"). Submitted by tools/slurm/run, which passes in the environment:
#   GRASPCELL (the executable), EXPERIMENT, OUT, SHARDS (N), and optionally
#   GRASPCELL_ARGS (more options, e.g. --no-timing) and JOBS (threads, default
#   the task's CPUs).
# A rerun of a task resumes its shard, so requeued or failed tasks finish
# without duplicating rows.
#SBATCH --job-name=graspcell-experiment
#SBATCH --cpus-per-task=1
set -euo pipefail
: "${GRASPCELL:?}" "${EXPERIMENT:?}" "${OUT:?}" "${SHARDS:?}" "${SLURM_ARRAY_TASK_ID:?}"
i=$SLURM_ARRAY_TASK_ID
jobs=${JOBS:-${SLURM_CPUS_PER_TASK:-1}}
resume=()
[ -s "$OUT/shard-$i/results.jsonl" ] && resume=(--resume)
# shellcheck disable=SC2086  # GRASPCELL_ARGS is a list of options
exec "$GRASPCELL" experiment "$EXPERIMENT" --out "$OUT/shard-$i" --shard "$i/$SHARDS" --jobs "$jobs" \
  "${resume[@]}" ${GRASPCELL_ARGS:-}
