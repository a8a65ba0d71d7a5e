#!/usr/bin/env bash
# One task of the Slurm array job of a sharded bake (docs/baker.md, "A farm"): task I of an array
# of N bakes shard I/N. Submitted by scripts/farm/submit.sh, which sets:
#   MERIDIAN    the meridian program (on a path every node sees)
#   FARM_OUT    the shared folder the parts are written to (part-I.mbake)
#   FARM_SHARDS N
#   FARM_ARGS   the bake's options (scene, settings), the same for every task and the merge
#SBATCH --job-name=meridian-shard
#SBATCH --ntasks=1
set -euo pipefail
i=${SLURM_ARRAY_TASK_ID:?not a task of an array job}
# shellcheck disable=SC2086 # FARM_ARGS is a list of options
exec "$MERIDIAN" bake $FARM_ARGS --quiet --shard "$i/$FARM_SHARDS" --out "$FARM_OUT/part-$i.mbake"
