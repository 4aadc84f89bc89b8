#!/usr/bin/env bash
# A dockplan design sweep as a Slurm job array, and a merge job that runs after every task
# succeeded. Submit from the repository (or wherever SWEEP resolves), with a folder every node can
# write (a shared file system):
#
#   SWEEP=models/sweeps/mount_upper_arm.yaml OUT=$HOME/sweep-design TASKS=16 scripts/slurm/sweep.sbatch
#
# Run as a plain script it submits itself: the array (one shard per task, `dockplan sweep --shard
# slurm` reads SLURM_ARRAY_TASK_ID / _MIN / _COUNT) and the merge with --dependency=afterok, so a
# failed shard leaves the merge pending instead of merging a partial sweep. A rerun of a failed
# task finds its finished candidates in the analysis cache ($XDG_CACHE_HOME/dockplan, put it on the
# shared file system too to share it between nodes).
#
# Not run on a cluster by the project: the sharding and merge are tested as an array would run
# them (tests/sweep), without Slurm.
#SBATCH --job-name=dockplan-sweep
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
set -euo pipefail
: "${SWEEP:?set SWEEP to the sweep file}" "${OUT:?set OUT to a shared output folder}"
DOCKPLAN=${DOCKPLAN:-dockplan}

if [ -z "${SLURM_JOB_ID:-}" ]; then
  tasks=${TASKS:-8}
  array=$(sbatch --parsable --array=1-"$tasks" --export=ALL,SWEEP="$SWEEP",OUT="$OUT",DOCKPLAN="$DOCKPLAN" "$0")
  sbatch --dependency=afterok:"$array" --job-name=dockplan-sweep-merge --export=ALL,OUT="$OUT",DOCKPLAN="$DOCKPLAN" \
    --wrap "$DOCKPLAN sweep-merge \"$OUT\""
  echo "submitted array job $array ($tasks shards) and its merge"
  exit 0
fi

"$DOCKPLAN" sweep "$SWEEP" --out "$OUT" --shard slurm --threads "${SLURM_CPUS_PER_TASK:-1}"
