#!/bin/bash
# One shard of a rally sweep per Slurm array task. Submit from the repository root, on a
# filesystem every node sees (the tasks read the sweep file, its base scenario and the tracks
# from there), with the array and the shard count given together:
#
#   sbatch --array=0-15 --export=ALL,SHARDS=16,RESULTS=/shared/sweeps sweeps/slurm/sweep.sbatch
#
# Environment (sbatch passes the submitter's environment on; --export=ALL,... adds to it):
#   SHARDS   the N of --shard I/N: the array's size. Required and never derived from the array
#            (SLURM_ARRAY_TASK_COUNT is 1 when a single failed task is submitted again).
#   RESULTS  shared directory; shard I writes RESULTS/shard-I/<sweep name>/runs/. Required.
#   SWEEP    the sweep file (default scenarios/sweeps/particles.yaml).
#   RALLY    the rally binary, by absolute path or on PATH of the compute nodes (default rally).
#
# A task that was cancelled, timed out or lost its node is submitted again on its own, with the
# same SHARDS and RESULTS (`sbatch --array=3 ...`): its finished runs are skipped.
#SBATCH --job-name=rally-sweep
#SBATCH --cpus-per-task=4
set -euo pipefail
: "${SHARDS:?set SHARDS to the number of array tasks (the N of --shard I/N)}"
: "${RESULTS:?set RESULTS to a directory every node sees}"
: "${SLURM_ARRAY_TASK_ID:?submit as a job array (sbatch --array=0-N-1)}"
SWEEP=${SWEEP:-scenarios/sweeps/particles.yaml}
RALLY=${RALLY:-rally}
# --jobs from the allocation, not the node: without a task plugin that pins CPUs, rally sees
# every core of the node and by default would start that many runs in each task.
exec "$RALLY" sweep "$SWEEP" --shard "${SLURM_ARRAY_TASK_ID}/${SHARDS}" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet --out "${RESULTS}/shard-${SLURM_ARRAY_TASK_ID}"
