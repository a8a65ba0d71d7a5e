#!/usr/bin/env python3
"""Prints how finely a bake's 8-bit codes resolve the values the BC6H export is measured on
(docs/export.md, "Why one colour per texel failed"): over every colour value of a non-empty probe
that is at least 1 % of that probe's largest value, the relative code step
(E(q + 1) - E(q - 1)) / 2 / E(q) of the cube encoding E = M (q / 255)^3 (docs/bake-format.md,
"What a value means") — the rounding that each channel of a stored value already carries.

    scripts/mbake-code-steps.py BAKE.mbake
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import meridian_mbake as mb  # noqa: E402


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip().splitlines()[-1].strip(), file=sys.stderr)
        return 2
    try:
        f = mb.open(sys.argv[1])
    except mb.MbakeError as e:
        print(e, file=sys.stderr)
        return 1
    h = f.header
    n, times = h.settings.sector_probes, h.time_count()
    steps = []
    for k in range(len(h.sectors)):
        sec = f.read_sector(k)
        for p, rec in enumerate(sec.probes):
            if rec.state == mb.PROBE_EMPTY:
                continue
            codes = [sec.texture[mb.sector_texel_offset(n, p % n, p // n, c, t) + b]
                     for t in range(times) for b in range(4) for c in range(3)]
            m = sec.scales[p]
            largest = max(mb.decode_irradiance(q, m) for q in codes)
            for q in codes:
                e = mb.decode_irradiance(q, m)
                if e > 0 and e >= 0.01 * largest:
                    up = mb.decode_irradiance(min(q + 1, 255), m)
                    down = mb.decode_irradiance(q - 1, m)
                    steps.append((up - down) / 2 / e)
    if not steps:
        print("%s: no measured values" % sys.argv[1])
        return 0
    steps.sort()
    share = sum(s > 0.06 for s in steps) / len(steps)
    print("%s: %d values, relative code step median %.1f %%, 95th percentile %.1f %%, "
          "%.1f %% of the values with a step above 6 %% (rounding above 3 %%)"
          % (sys.argv[1], len(steps), 100 * steps[len(steps) // 2],
             100 * steps[len(steps) * 95 // 100], 100 * share))
    return 0


if __name__ == "__main__":
    sys.exit(main())
