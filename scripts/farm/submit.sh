#!/usr/bin/env bash
# Submits a sharded bake to Slurm (docs/baker.md, "A farm"): an array job of N shard tasks and a
# merge job that depends on it (afterok: it runs only when every shard succeeded; a failed shard
# cancels the merge, --kill-on-invalid-dep, and nothing is written).
#
#   scripts/farm/submit.sh MERIDIAN OUT_DIR N RESULT.mbake BAKE_OPTIONS...
#
# OUT_DIR and RESULT must be on storage every node sees. Prints the two job ids
# ("ARRAY MERGE"). Extra sbatch options go in SBATCH_EXTRA (e.g. "--partition=bake --mem=4G").
set -euo pipefail
[ $# -ge 4 ] || { echo "usage: $0 MERIDIAN OUT_DIR N RESULT.mbake BAKE_OPTIONS..." >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
meridian=$(realpath "$1")
out=$(realpath -m "$2")
shards=$3
result=$(realpath -m "$4")
shift 4
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "submit: N '$shards' is not a positive integer" >&2; exit 2; }
[ -x "$meridian" ] || { echo "submit: $meridian is not an executable" >&2; exit 2; }
mkdir -p "$out"
export MERIDIAN="$meridian" FARM_OUT="$out" FARM_SHARDS="$shards" FARM_RESULT="$result"
export FARM_ARGS="$*"
# shellcheck disable=SC2086 # SBATCH_EXTRA is a list of options
array=$(sbatch --parsable ${SBATCH_EXTRA:-} --array="0-$((shards - 1))" \
  --output="$out/shard-%a.log" --export=ALL "$here/bake-shard.sbatch")
array=${array%%;*}
# shellcheck disable=SC2086
merge=$(sbatch --parsable ${SBATCH_EXTRA:-} --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --output="$out/merge.log" --export=ALL "$here/merge.sbatch")
echo "$array ${merge%%;*}"
