#!/bin/bash
# The N shards of grade_class.sbatch merged into OUT/gradebook (grades.csv and <student>/result.json, byte
# for byte what one `grader grade` of the whole class writes), once every array task has succeeded:
#
#   sbatch --dependency=afterok:$job merge_class.sbatch OUT N
#
# All N shard folders are named, so a missing one stops the merge with its name (exit status 2).
#SBATCH --job-name=merge-class
#SBATCH --cpus-per-task=1
#SBATCH --mem=1G
#SBATCH --time=00:10:00
#SBATCH --output=%x-%j.out
set -euo pipefail
out=$1 shards=$2
dirs=()
for ((i = 1; i <= shards; i++)); do dirs+=("$out/shard-$i"); done
exec "${GRADER:-grader}" merge "${dirs[@]}" --out "$out/gradebook"
