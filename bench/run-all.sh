#!/usr/bin/env bash
# Runs every benchmark with --json and writes one table of all their figures, so that the GPU
# figures of a machine are taken in one command (README.md, "Using it"; docs/renderer.md).
#
#   bench/run-all.sh [--build DIR] [--out DIR] [--quick]
#
# --build: the build folder holding bin/bench_* (default build); --out: where the results go
# (default bench-results): NAME.json per benchmark, NAME.log (its text output) and results.md,
# the table (benchmark, figure, value, unit, device). --quick: small sizes and few frames, a
# smoke run of the script itself (the figures are then not the documented ones).
# Exit status: 0 when every benchmark ran; 1 when one failed (the table still lists the others
# and names the failure); 2 for a usage error.
set -uo pipefail

build=build
out=bench-results
quick=0
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --quick) quick=1; shift ;;
    *) echo "usage: bench/run-all.sh [--build DIR] [--out DIR] [--quick]" >&2; exit 2 ;;
  esac
done
if ! ls "$build"/bin/bench_* >/dev/null 2>&1; then
  echo "run-all: no $build/bin/bench_* (build with -DMERIDIAN_BENCH=ON first)" >&2
  exit 2
fi
mkdir -p "$out"

# Arguments per benchmark: the documented defaults, or small ones with --quick.
args_for() {
  if [ "$quick" = 0 ]; then return; fi
  case "$1" in
    bench_bake) echo "--navmesh-size 80 --grid-size 80 --threads 2" ;;
    bench_fog) echo "--frames 1 --froxels 40x24x16 --size 64" ;;
    bench_rain) echo "--frames 1 --resolution 160x90 --drops 9000" ;;
    bench_render) echo "--frames 1 --resolution 160x90 --size 96" ;;
    bench_ssao) echo "--frames 2 --resolution 96x54 --rays 16 --size 64" ;;
    bench_ssr) echo "--frames 1 --resolution 96x54 --size 64" ;;
  esac
}

status=0
jsons=()
for exe in "$build"/bin/bench_*; do
  name=$(basename "$exe")
  # shellcheck disable=SC2046
  echo "run-all: $name $(args_for "$name")" >&2
  if "$exe" $(args_for "$name") --json >"$out/$name.json" 2>"$out/$name.log"; then
    jsons+=("$out/$name.json")
  else
    echo "run-all: $name failed (exit $?), see $out/$name.log" >&2
    status=1
    [ -s "$out/$name.json" ] && jsons+=("$out/$name.json")
  fi
done
# Also the sharded bake (bench_bake --shards 4: overhead of sharding, balance, merge time).
echo "run-all: bench_bake --shards 4" >&2
if "$build/bin/bench_bake" --shards 4 --navmesh-size "$([ "$quick" = 0 ] && echo 120 || echo 60)" \
    --threads 2 --json >"$out/bench_bake_shards.json" 2>"$out/bench_bake_shards.log"; then
  jsons+=("$out/bench_bake_shards.json")
else
  echo "run-all: bench_bake --shards 4 failed, see $out/bench_bake_shards.log" >&2
  status=1
fi
# Also the GPU bake against the CPU bake (bench_bake --device both: per-stage seconds of both
# paths, the speed-up of relight + projection, and that the files are the same bytes).
echo "run-all: bench_bake --device both" >&2
if "$build/bin/bench_bake" --device both --navmesh-size "$([ "$quick" = 0 ] && echo 120 || echo 40)" \
    --threads 2 --json >"$out/bench_bake_device.json" 2>"$out/bench_bake_device.log"; then
  jsons+=("$out/bench_bake_device.json")
else
  echo "run-all: bench_bake --device both failed, see $out/bench_bake_device.log" >&2
  status=1
  [ -s "$out/bench_bake_device.json" ] && jsons+=("$out/bench_bake_device.json")
fi
# Also the cold-cache streaming figures (bench_render --cold: sector reads from the disk).
if [ -x "$build/bin/bench_render" ]; then
  echo "run-all: bench_render --cold" >&2
  if "$build/bin/bench_render" $(args_for bench_render) --cold --json \
      >"$out/bench_render_cold.json" 2>"$out/bench_render_cold.log"; then
    jsons+=("$out/bench_render_cold.json")
  else
    echo "run-all: bench_render --cold failed, see $out/bench_render_cold.log" >&2
    status=1
  fi
fi

python3 - "$out/results.md" "${jsons[@]}" <<'PY'
import json, sys
rows = []
for path in sys.argv[2:]:
    try:
        with open(path) as f:
            j = json.load(f)
    except (OSError, ValueError) as e:
        rows.append((path, "(no JSON: %s)" % e, "", "", ""))
        continue
    for fig in j.get("figures", []):
        v = fig["value"]
        text = ("%.4g" % v) if isinstance(v, float) else str(v)
        rows.append((j["bench"], fig["name"], text, fig.get("unit", ""), j.get("device", "")))
    if j.get("exit_code"):
        rows.append((j["bench"], "(failed, exit %d)" % j["exit_code"], "", "", j.get("device", "")))
lines = ["| benchmark | figure | value | unit | device |", "|---|---|---:|---|---|"]
lines += ["| %s | %s | %s | %s | %s |" % r for r in rows]
with open(sys.argv[1], "w") as f:
    f.write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
echo "run-all: table in $out/results.md" >&2
exit $status
