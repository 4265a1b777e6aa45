#!/bin/bash
# One shard of a `surfnav sweep` per task of a Slurm job array (docs/cluster.md, "Slurm").
#
#   JOBID=$(sbatch --parsable cluster/slurm/sweep.sbatch)
#   sbatch --dependency=afterok:$JOBID cluster/slurm/merge.sbatch
#
# Task K of the array writes shard K of M (M = the array's size, from SLURM_ARRAY_TASK_COUNT) into
# $OUT/shard-$SLURM_ARRAY_TASK_ID. Another number of shards: `sbatch --array=0-63 ...` (step 1 only).
# Overridable by the environment (sbatch passes the submitting shell's environment on):
#   SURFNAV      the surfnav binary                      [surfnav, from PATH]
#   SCENARIO     scenario file (TOML)                    [empty: the paper's, embedded in the binary]
#   N            number of starts of the whole sweep     [100000]
#   SEED         seed                                    [1]
#   OUT          folder of the shards, on a shared disk  [sweep]
#   SWEEP_FLAGS  more flags, e.g. "--random-targets --in-target-cell"  [none]
# Relative paths are relative to the folder sbatch was run in. The #SBATCH lines are comments to bash:
# `SLURM_ARRAY_TASK_ID=0 SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_COUNT=8 bash sweep.sbatch` runs a task.
#SBATCH --job-name=surfnav-sweep
#SBATCH --array=0-7
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --output=surfnav-sweep-%A_%a.log

set -euo pipefail

SURFNAV=${SURFNAV:-surfnav}
SCENARIO=${SCENARIO:-}
N=${N:-100000}
SEED=${SEED:-1}
OUT=${OUT:-sweep}
SWEEP_FLAGS=${SWEEP_FLAGS:-}

: "${SLURM_ARRAY_TASK_ID:?not a task of a job array: submit with sbatch (see the top of this file)}"
dir=$OUT/shard-$SLURM_ARRAY_TASK_ID
mkdir -p "$OUT"

args=(sweep)
[[ -n $SCENARIO ]] && args+=("$SCENARIO")
args+=(--n "$N" --seed "$SEED" --out "$dir")
# One worker thread per CPU Slurm gave the task.
[[ -n ${SLURM_CPUS_PER_TASK:-} ]] && args+=(--threads "$SLURM_CPUS_PER_TASK")
# shellcheck disable=SC2206 # SWEEP_FLAGS is a list of flags, split on spaces on purpose
args+=($SWEEP_FLAGS)

# The shard K/M is read from SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT.
rc=0
"$SURFNAV" "${args[@]}" || rc=$?
# Exit 1: some start collided, and the shard is still complete (shard.json is written last). That is a
# result of the sweep, not a failure of the task: exit 0 so that the merge's afterok dependency holds (the
# merged summary.json and the merge's own exit status report the collisions).
if [[ $rc -eq 1 && -f $dir/shard.json ]]; then
    echo "shard $dir: some starts collided (see its sweep.csv); the shard is complete" >&2
    rc=0
fi
exit "$rc"
