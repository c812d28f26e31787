#!/bin/bash
# One shard of a class per Slurm array task; merge_class.sbatch, a job that depends on them all, merges:
#
#   job=$(sbatch --parsable --array=1-N grade_class.sbatch SUBMISSIONS OUT N)
#   sbatch --dependency=afterok:$job merge_class.sbatch OUT N
#
# Array task I runs `grader grade SUBMISSIONS --out OUT/shard-I --shard I/N` (shards are numbered from 1,
# like --array=1-N). N is an argument, not SLURM_ARRAY_TASK_COUNT, so that one task can be run again
# alone (sbatch --array=I ...: it resumes its shard). A task whose grade exits non-zero (1: some students
# could not be graded, rerun it) fails, and afterok then never starts the merge. GRADER is the grader's
# command (default: grader on PATH); sbatch hands the submitting shell's environment to the job. Use
# absolute paths on a disk that every node and the merge job see.
#SBATCH --job-name=grade-class
#SBATCH --cpus-per-task=2
#SBATCH --mem=8G
#SBATCH --time=01:00:00
#SBATCH --output=%x-%A_%a.out
set -euo pipefail
submissions=$1 out=$2 shards=$3
exec "${GRADER:-grader}" grade "$submissions" --out "$out/shard-$SLURM_ARRAY_TASK_ID" \
    --shard "$SLURM_ARRAY_TASK_ID/$shards" --jobs "${SLURM_CPUS_PER_TASK:-1}"
