#!/bin/bash
# Merges the shards of cluster/slurm/sweep.sbatch into what one `surfnav sweep` writes, once every task
# of the array has finished (docs/cluster.md, "Slurm"):
#
#   JOBID=$(sbatch --parsable cluster/slurm/sweep.sbatch)
#   sbatch --dependency=afterok:$JOBID cluster/slurm/merge.sbatch
#
# Overridable by the environment, as for sweep.sbatch:
#   SURFNAV  the surfnav binary                                [surfnav, from PATH]
#   OUT      the folder of the shards (shard-0, shard-1, ...)  [sweep]
#   MERGED   the folder of the merged summary.json, sweep.csv and figures  [$OUT/merged]
# The merge refuses, naming the folder, a shard missing, incomplete or of another sweep, so that stale
# shard-* folders of an earlier sweep in $OUT are an error, not mixed in. Exit 1: some start collided.
#SBATCH --job-name=surfnav-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --output=surfnav-merge-%j.log

set -euo pipefail

SURFNAV=${SURFNAV:-surfnav}
OUT=${OUT:-sweep}
MERGED=${MERGED:-$OUT/merged}

shopt -s nullglob
shards=("$OUT"/shard-*)
if [[ ${#shards[@]} -eq 0 ]]; then
    echo "error: no shard folders $OUT/shard-*" >&2
    exit 2
fi

exec "$SURFNAV" sweep merge "${shards[@]}" --out "$MERGED"
