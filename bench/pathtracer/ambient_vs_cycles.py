#!/usr/bin/env python3
"""The full ambient light at probes of the town against Cycles, an independent production path
tracer (docs/baker.md, "Against Cycles"; issue 13's headline check).

What it does, all from the command line a user has:
  1. `meridian bake` the town at the chosen hours (default settings otherwise) and
     `meridian export-scene` the same world as .glb;
  2. picks probes of four kinds from the bake's own sky sets (python/meridian_mbake.py): open
     (plazas, quays), street, covered (arcades, passages) and wall (one side much darker);
  3. `meridian sky` writes each hour's sky radiance map and main light for the weather;
  4. `meridian probe --weather` gives the model's ambient at each probe and hour: the sun bounce
     (probe values x main light) and the sky (sky set x the weather's ambient cube), per basis
     direction;
  5. Blender renders, at each probe, a lat-long panorama with the sun alone and with the sky
     alone (Lambertian base colours, --bounces diffuse bounces, two seeds), and integrates the
     irradiance facing each basis direction (cycles_irradiance.py);
  6. prints, per term and in total, the RMS relative error per value (basis direction x RGB
     channel), the energy bias, the same per kind of probe and per hour, and Cycles' own noise
     (the two seeds' difference). Exit 1 when the total's RMS is over --limit.

Needs Blender with Cycles (Debian: `blender`, `python3-numpy`; `scripts/install-deps.sh
--pathtracer` installs them). About 10-30 minutes on 2 cores at the defaults.
"""
import argparse
import json
import math
import os
import random
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "python"))
import meridian_mbake as mb  # noqa: E402

KINDS = ("open", "street", "covered", "wall")


def run(cmd, log, output=True):
    """Runs cmd, its stderr (and with output=False its stdout) appended to the log; returns its
    stdout."""
    with open(log, "a") as f:
        f.write("$ " + " ".join(cmd) + "\n")
        f.flush()
        r = subprocess.run(cmd, stdout=subprocess.PIPE if output else f, stderr=f, text=True,
                           env=blender_env())
    if r.returncode != 0:
        sys.exit("ambient_vs_cycles: %s failed (exit %d); see %s" % (cmd[0], r.returncode, log))
    return r.stdout


def blender_env():
    """The environment without a Python installation of its own on PATH (pyenv and the like):
    Blender's embedded Python takes its standard library from the first python3 on PATH, and
    Debian's Blender needs Debian's, whose dist-packages hold numpy for its glTF importer."""
    env = dict(os.environ)
    env["PATH"] = os.pathsep.join(
        p for p in env.get("PATH", "").split(os.pathsep)
        if not os.path.exists(os.path.join(p, "python3")) or p in ("/usr/bin", "/bin"))
    for k in ("PYTHONHOME", "PYTHONPATH"):
        env.pop(k, None)
    return env


def luminance(c):
    return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]


def classify(sky):
    """A probe's kind from its sky set (unit sky / pi per basis direction): an open lobe tilted
    35 degrees up sees (1 + sin 35.3)/2 = 0.79 of the sky."""
    up = [luminance(sky[i]) / 0.789 for i in range(3)]
    mean = sum(up) / 3.0
    if mean < 0.35:
        return "covered"
    if max(up) > 0.2 and min(up) < 0.5 * max(up):
        return "wall"
    return "open" if mean > 0.75 else "street"


def pick_probes(bake_path, count, seed):
    bake = mb.open(bake_path)
    h = bake.header
    n = h.settings.sector_probes
    pools = {k: [] for k in KINDS}
    for index, entry in enumerate(h.sectors):
        sector = bake.read_sector(index)
        for v in range(n):
            for u in range(n):
                rec = sector.probes[v * n + u]
                if rec.state != mb.PROBE_BAKED:
                    continue
                sky = bake.decode_sky(sector, u, v)
                if max(luminance(s) for s in sky) <= 0.0:
                    continue
                pools[classify(sky)].append((entry.i, entry.j, u, v, rec.z))
    rng = random.Random(seed)
    chosen = []
    per = count // len(KINDS)
    for k in KINDS:
        rng.shuffle(pools[k])
        chosen += [(k, p) for p in pools[k][:per]]
    rest = [(k, p) for k in KINDS for p in pools[k][per:]]
    rng.shuffle(rest)
    chosen += rest[: count - len(chosen)]
    return bake, chosen, {k: len(pools[k]) for k in KINDS}


def stats(pairs):
    """RMS of (model - cycles) / max(cycles, floor) over the values, and the energy bias. The
    floor, 1 % of the probe's largest total value, keeps a term's near-zero values (a side lobe
    that sees no sunlit surface) from dominating the RMS by their relative error."""
    if not pairs:
        return float("nan"), float("nan")
    sq = sum(((m - c) / max(c, f)) ** 2 for m, c, f in pairs)
    bias = sum(p[0] for p in pairs) / sum(p[1] for p in pairs) - 1.0
    return math.sqrt(sq / len(pairs)), bias


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--meridian", default=os.path.join(ROOT, "build", "bin", "meridian"))
    ap.add_argument("--blender", default="blender")
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "pathtracer"))
    ap.add_argument("--size", type=float, default=200.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--hours", default="9,15")
    ap.add_argument("--weather", default="clear")
    ap.add_argument("--probes", type=int, default=40)
    ap.add_argument("--width", type=int, default=128, help="panorama width (height: width / 2)")
    ap.add_argument("--spp", type=int, default=128, help="samples per pixel per seed (2 seeds)")
    ap.add_argument("--bounces", type=int, default=8, help="Cycles' diffuse bounces")
    ap.add_argument("--sky", choices=("weather", "uniform"), default="weather",
                    help="the weather's sky map, or a uniform sky of radiance 1 (the sky set's "
                    "own definition: checks the transport alone)")
    ap.add_argument("--true", action="store_true",
                    help="compare with the true irradiance facing each basis direction, also "
                    "for an SH L1 bake (adds the basis' own error)")
    ap.add_argument("--bake-args", default="", help="more `meridian bake` options")
    ap.add_argument("--limit", type=float, default=0.05, help="RMS of the total that fails")
    ap.add_argument("--json", help="also write the results here")
    ap.add_argument("--report-only", action="store_true",
                    help="print the comparison of the runs already in --work (no bake, no render)")
    ap.add_argument("--probes-from", help="the probes of an earlier run's --json (the same "
                    "points for another bake setting: a bake's sky sets, which choose the "
                    "probes, change with its settings)")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    log = os.path.join(a.work, "log.txt")
    bake_path = os.path.join(a.work, "town.mbake")
    glb = os.path.join(a.work, "town.glb")
    hours = [float(x) for x in a.hours.split(",")]
    if a.report_only:
        saved = json.load(open(os.path.join(a.work, "model.json")))
        model = {(int(k.split("|")[0]), float(k.split("|")[1])): v for k, v in saved.items()}
        cfg = json.load(open(os.path.join(a.work, "cycles-config.json")))
        report(a, hours, cfg["probes"], model, json.load(open(cfg["out"])), cfg["times"])
    open(log, "w").close()
    t0 = time.time()
    run([a.meridian, "bake", "--quiet", "--size", str(a.size), "--seed", str(a.seed), "--times",
         a.hours, "--out", bake_path] + a.bake_args.split(), log)
    run([a.meridian, "export-scene", "--size", str(a.size), "--seed", str(a.seed), "--out", glb],
        log)
    bake, chosen, pools = pick_probes(bake_path, a.probes, a.seed)
    print("bake and export: %.0f s; probes by kind in the bake: %s" % (
        time.time() - t0, ", ".join("%s %d" % (k, pools[k]) for k in KINDS)))
    given = json.load(open(a.probes_from))["probes"] if a.probes_from else None

    # The model, per probe and hour, and each hour's light.
    times, model = [], {}
    probes = []
    for idx, (kind, (i, j, u, v, z)) in enumerate(chosen if given is None else
                                                  [(g["kind"], (0, 0, 0, 0, 0)) for g in given]):
        pos = None if given is None else given[idx]["position"]
        for hour in hours:
            if pos is None:
                # The probe's position: the nearest probe of its column's cell centre.
                s = bake.header
                x = s.grid.origin_x + (i * s.settings.sector_probes + u + 0.5) * s.settings.spacing
                y = s.grid.origin_y + (j * s.settings.sector_probes + v + 0.5) * s.settings.spacing
                pos = [x, y, z]
            out = json.loads(run([a.meridian, "probe", "--quiet", "--bake", bake_path, "--at",
                                  "%r,%r,%r" % tuple(pos), "--time", repr(hour), "--weather",
                                  a.weather, "--json"], log))
            if out["distance"] > 1e-3:
                sys.exit("ambient_vs_cycles: probe (%d, %d, %d, %d) at %s: the nearest probe is "
                         "%.3f m away" % (i, j, u, v, pos, out["distance"]))
            pos = out["position"]
            model[(idx, hour)] = out
        probes.append({"id": str(idx), "kind": kind, "position": pos})
    basis = model[(0, hours[0])]["basis"]
    for hour in hours:
        exr = os.path.join(a.work, "sky-%g.exr" % hour)
        sky = json.loads(run([a.meridian, "sky", "--quiet", "--bake", bake_path, "--weather",
                              a.weather, "--time", repr(hour), "--out", exr, "--json"], log))
        times.append({"hour": hour, "sky_map": exr, "direction": sky["main_light"]["direction"],
                      "irradiance": sky["main_light"]["irradiance"],
                      "angular_radius": sky["main_light"]["angular_radius"],
                      "ambient_cube": sky["ambient_cube"]})
    with open(os.path.join(a.work, "model.json"), "w") as f:
        json.dump({"%d|%r" % k: v for k, v in model.items()}, f)
    cfg = {"scene": glb, "out": os.path.join(a.work, "cycles.json"), "width": a.width,
           "spp": a.spp, "bounces": a.bounces, "normals": basis, "probes": probes,
           "times": times, "sky": a.sky}
    cfg_path = os.path.join(a.work, "cycles-config.json")
    with open(cfg_path, "w") as f:
        json.dump(cfg, f)
    t1 = time.time()
    run([a.blender, "-b", "--factory-startup", "-noaudio", "--python-exit-code", "1", "-P",
         os.path.join(HERE, "cycles_irradiance.py"), "--", cfg_path], log, output=False)
    cycles = json.load(open(cfg["out"]))
    print("Cycles %s: %d probes x %d hours, %dx%d panoramas, 2 x %d spp, %d bounces: %.0f s" % (
        cycles["blender"], len(probes), len(hours), a.width, a.width // 2, a.spp, a.bounces,
        time.time() - t1))
    report(a, hours, probes, model, cycles, times)


def report(a, hours, probes, model, cycles, times):
    basis_kind = model[(0, hours[0])]["basis_kind"]
    print("basis %s; Cycles' values: %s" % (basis_kind, "the true irradiance facing each "
          "direction" if a.true or basis_kind != "sh1" else "the SH L1 irradiance of its "
          "radiance at each direction (what the bake stores)"))
    terms = {"sun bounce": "sun", "sky": "sky", "total": "total"}
    rows = {}  # (term, kind or "all", hour or None) -> [(model, cycles)]
    noise = []
    scale_sq, scale_n = 0.0, 0
    for ti, entry in enumerate(cycles["times"]):
        hour = entry["hour"]
        cube = times[ti]["ambient_cube"]
        check = [abs(entry["sky_cube"][f][c] / cube[f][c] - 1.0) for f in range(5) for c in range(3)]
        if a.sky == "weather":
            print("%g h: the sky map in Cycles against the renderer's ambient cube: worst face %.2f %%"
                  % (hour, 100.0 * max(check)))
        for p in entry["probes"]:
            pid = int(p["id"])
            kind = probes[pid]["kind"]
            w = model[(pid, hour)]["weather"]
            m = {"sun": w["sun_bounce"], "sky": w["sky"], "total": w["total"]}
            if a.sky == "uniform":
                # The sky set is E / pi for a unit sky (docs/bake-format.md, "SKYS").
                sky = model[(pid, hour)]["sky"]
                m["sky"] = [[math.pi * sky[b][k] for k in range(3)] for b in range(4)]
                m["total"] = [[m["sun"][b][k] + m["sky"][b][k] for k in range(3)]
                              for b in range(4)]
            # Like with like: an SH L1 bake stores the SH L1 irradiance at the 4 directions, so
            # Cycles' radiance is projected the same way; the seed's basis stores the irradiance
            # facing each direction. --true compares with the true irradiance for either.
            key = "_sh1" if basis_kind == "sh1" and not a.true else ""
            c = {"sun": p["sun" + key], "sky": p["sky" + key]}
            c["total"] = [[c["sun"][b][k] + c["sky"][b][k] for k in range(3)] for b in range(4)]
            peak = max(c["total"][b][k] for b in range(4) for k in range(3))
            if peak <= 0.0:
                sys.exit("ambient_vs_cycles: probe %d at %g h: Cycles gives no light" % (pid, hour))
            for b in range(4):
                for k in range(3):
                    noise.append((p["sun_noise"][b][k] + p["sky_noise"][b][k]) / c["total"][b][k])
                    scale_sq += ((m["total"][b][k] - c["total"][b][k]) / peak) ** 2
                    scale_n += 1
                    for name, t in terms.items():
                        pair = (m[t][b][k], c[t][b][k], 0.01 * peak)
                        if pair[1] <= 0.0:
                            continue
                        for key in ((name, "all", None), (name, kind, None), (name, "all", hour),
                                    (name, "direction %d" % b, None)):
                            rows.setdefault(key, []).append(pair)
    print()
    print("%-22s %12s %12s %12s" % ("", "sun bounce", "sky", "total"))
    print("%-22s %12s %12s %12s" % ("", "RMS / bias", "RMS / bias", "RMS / bias"))
    groups = [("all", None)] + [(k, None) for k in KINDS] + [("all", h) for h in hours] + [
        ("direction %d" % b, None) for b in range(4)]
    result = {}
    for g, h in groups:
        label = g if h is None else "%g h" % h
        n = len(rows.get(("total", g, h), []))
        if n == 0:
            continue
        cells = []
        for name in terms:
            r, bias = stats(rows.get((name, g, h), []))
            cells.append("%5.1f / %+5.1f" % (100 * r, 100 * bias))
            result["%s|%s|%s" % (name, g, h)] = {"rms": r, "bias": bias, "values": n}
        print("%-22s %12s %12s %12s   (%d values)" % (label, cells[0], cells[1], cells[2], n))
    rms_noise = math.sqrt(sum(x * x for x in noise) / len(noise))
    total_rms, total_bias = stats(rows[("total", "all", None)])
    print()
    print("RMS per value of the probe's largest: %.2f %%; Cycles' own noise (RMS of the "
          "estimate per value): %.2f %%" % (100 * math.sqrt(scale_sq / scale_n), 100 * rms_noise))
    print("full ambient against Cycles: RMS %.2f %% (limit %.1f %%), bias %+.2f %%" % (
        100 * total_rms, 100 * a.limit, 100 * total_bias))
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"groups": result, "noise": rms_noise, "probes": probes}, f, indent=1)
    sys.exit(0 if total_rms <= a.limit else 1)


if __name__ == "__main__":
    main()
