#!/usr/bin/env bash
# The merge job of a sharded bake (docs/baker.md, "A farm"): runs after every task of the array
# job succeeded (sbatch --dependency=afterok:ARRAY, scripts/farm/submit.sh) and writes the bake.
#   MERIDIAN, FARM_OUT, FARM_SHARDS as for bake-shard.sbatch; FARM_RESULT the file to write
#SBATCH --job-name=meridian-merge
#SBATCH --ntasks=1
set -euo pipefail
parts=()
for ((i = 0; i < FARM_SHARDS; ++i)); do parts+=("$FARM_OUT/part-$i.mbake"); done
exec "$MERIDIAN" merge "${parts[@]}" --out "$FARM_RESULT"
