#!/usr/bin/env bash
# The CTest `farm` (docs/baker.md, "A farm"): starts a single-node Slurm cluster on this machine
# (slurm-local.sh), submits the sharded bake of the town with 4 shards (submit.sh: an array job
# and a merge job that depends on it), waits for it, and compares the merged file with the
# single-process bake byte for byte. Fails with the reason when Slurm cannot start or a job fails;
# it never passes without the comparison. The cluster is stopped on every exit.
#
#   scripts/farm/test-slurm.sh MERIDIAN WORK_DIR
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 MERIDIAN WORK_DIR" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
meridian=$(realpath "$1")
work=$(realpath -m "$2")
rm -rf "$work"
mkdir -p "$work"
# The cluster's folder is short and local: the munge socket's path must fit a Unix socket name
# (108 bytes), whatever the build folder's path. Its logs are copied to WORK_DIR at the end.
cluster=$(mktemp -d /tmp/meridian-slurm.XXXXXX)
trap '"$here/slurm-local.sh" stop "$cluster"; cp "$cluster"/*.log "$cluster/slurm.conf" "$work/" 2>/dev/null; rm -rf "$cluster"' EXIT

fail() {
  echo "farm test FAILED: $*" >&2
  for f in "$work"/out/*.log "$cluster/slurmctld.log"; do
    [ -f "$f" ] && { echo "--- $f" >&2; tail -n 15 "$f" >&2; }
  done
  exit 1
}

# Small enough for CI (a 5 x 5 sector grid of 4 x 4 columns), with collided probes whose
# replacement source lies in another shard (the merge must copy their bytes).
args="--scene town --size 80 --seed 3 --spacing 4 --sector-probes 4 --face-resolution 8 --times 6,12,18 --threads 1"

setup=$("$here/slurm-local.sh" start "$cluster") || fail "Slurm did not start (see above)"
eval "$setup"
echo "farm: Slurm is up ($SLURM_CONF)"

# shellcheck disable=SC2086
"$meridian" bake $args --quiet --out "$work/single.mbake" || fail "the single-process bake failed"

# shellcheck disable=SC2086
read -r array merge < <("$here/submit.sh" "$meridian" "$work/out" 4 "$work/merged.mbake" $args) ||
  fail "sbatch refused the jobs"
echo "farm: array job $array (4 shards), merge job $merge"

state=""
for _ in $(seq 600); do
  state=$(scontrol show job "$merge" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2 || true)
  case "$state" in
    COMPLETED) break ;;
    FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY | BOOT_FAIL | DEADLINE)
      fail "merge job $merge ended $state (array job: $(scontrol show job "$array" | grep -o 'JobState=[A-Z_]*' | sort | uniq -c | tr '\n' ' '))" ;;
  esac
  sleep 1
done
[ "$state" = COMPLETED ] || fail "merge job $merge not done after 600 s (state '$state')"
for i in 0 1 2 3; do
  [ -s "$work/out/part-$i.mbake" ] || fail "shard $i wrote no part"
done
cmp "$work/single.mbake" "$work/merged.mbake" ||
  fail "the merged bake differs from the single-process bake"
echo "farm: merged bake of 4 Slurm shards is byte-identical to the single-process bake ($(stat -c %s "$work/merged.mbake") bytes)"
