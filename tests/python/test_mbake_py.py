#!/usr/bin/env python3
"""CTest python_mbake: the Python reader (python/meridian_mbake.py) against the C++ reader
(include/meridian/mbake.h, called through its C API, libmeridian_mbake_c, with ctypes).

  test_mbake_py.py --meridian BIN --lib LIBMBAKE_C --example EXAMPLE.mbake --work DIR

1. On the example bake and on a small town bake (several sectors, 8 baked times, made here):
   the header, every sector's bytes and records, and the samples at random positions, hours and
   normals agree within 1e-6 (normalized irradiance, basis values, weight, confidence).
2. Validation: damaged copies of the example (random bytes of the header and small sections
   changed with their CRCs repaired, so that the range checks and not the CRCs decide; raw byte
   flips; truncations) are accepted or refused alike, with the same message.
3. The example's documented values (docs/bake-format.md, "The example bake") within 1e-6.
Exit 0 when all hold; 1 with a list of what did not.
"""
import argparse
import ctypes
import os
import random
import struct
import subprocess
import sys
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "python"))
import meridian_mbake as mb  # noqa: E402

TOLERANCE = 1e-6
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAILED:", what)


# ---- The C API through ctypes (include/meridian/mbake_c.h) ----
class FileInfo(ctypes.Structure):
    _fields_ = [
        ("version", ctypes.c_uint32), ("file_bytes", ctypes.c_uint64),
        ("content_hash", ctypes.c_uint64), ("world_kind", ctypes.c_char_p),
        ("world_path", ctypes.c_char_p), ("town_seed", ctypes.c_uint32),
        ("town_size", ctypes.c_float), ("latitude_deg", ctypes.c_double),
        ("longitude_deg", ctypes.c_double), ("timezone_hours", ctypes.c_double),
        ("year", ctypes.c_int32), ("month", ctypes.c_int32), ("day", ctypes.c_int32),
        ("placement", ctypes.c_uint32), ("spacing", ctypes.c_float),
        ("sector_probes", ctypes.c_uint32), ("probe_height", ctypes.c_float),
        ("face_resolution", ctypes.c_uint32), ("capture_distance", ctypes.c_float),
        ("shadow_texel", ctypes.c_float), ("ambient", ctypes.c_float),
        ("irradiance_max", ctypes.c_float), ("encoding_curve", ctypes.c_uint32),
        ("bounces", ctypes.c_uint32), ("basis", ctypes.c_uint32),
        ("grid_origin", ctypes.c_float * 2), ("sectors_x", ctypes.c_uint32),
        ("sectors_y", ctypes.c_uint32), ("sector_size", ctypes.c_float),
        ("time_count", ctypes.c_uint32), ("times", ctypes.c_float * 24),
        ("sector_count", ctypes.c_uint32), ("sector_texture_bytes", ctypes.c_uint32),
        ("has_sky", ctypes.c_uint32), ("sky_texture_bytes", ctypes.c_uint32),
        ("layers", ctypes.c_uint32)]


class Probe(ctypes.Structure):
    _fields_ = [("z", ctypes.c_float), ("state", ctypes.c_uint8), ("link_dx", ctypes.c_int8),
                ("link_dy", ctypes.c_int8), ("scale", ctypes.c_float)]


class SampleResult(ctypes.Structure):
    _fields_ = [("normalized", ctypes.c_float * 3), ("basis", (ctypes.c_float * 3) * 4),
                ("weight", ctypes.c_float), ("confidence", ctypes.c_float),
                ("sky", ctypes.c_float * 3), ("sky_basis", (ctypes.c_float * 3) * 4)]


class CReader:
    def __init__(self, lib_path):
        lib = ctypes.CDLL(lib_path)
        lib.mbake_open_memory.restype = ctypes.c_void_p
        lib.mbake_open_memory.argtypes = [ctypes.c_char_p, ctypes.c_size_t, ctypes.c_char_p,
                                          ctypes.c_char_p, ctypes.c_size_t]
        lib.mbake_close.argtypes = [ctypes.c_void_p]
        lib.mbake_error.restype = ctypes.c_char_p
        lib.mbake_error.argtypes = [ctypes.c_void_p]
        lib.mbake_info.argtypes = [ctypes.c_void_p, ctypes.POINTER(FileInfo)]
        lib.mbake_read_sector.argtypes = [ctypes.c_void_p, ctypes.c_uint32, ctypes.c_char_p,
                                          ctypes.c_size_t, ctypes.POINTER(Probe), ctypes.c_size_t]
        lib.mbake_sector_layers.restype = ctypes.c_int32
        lib.mbake_sector_layers.argtypes = [ctypes.c_void_p, ctypes.c_uint32]
        lib.mbake_read_sector_layer.argtypes = [
            ctypes.c_void_p, ctypes.c_uint32, ctypes.c_uint32, ctypes.c_char_p, ctypes.c_size_t,
            ctypes.POINTER(Probe), ctypes.c_size_t]
        lib.mbake_read_sector_sky.argtypes = [ctypes.c_void_p, ctypes.c_uint32, ctypes.c_char_p,
                                              ctypes.c_size_t, ctypes.POINTER(ctypes.c_float),
                                              ctypes.c_size_t]
        lib.mbake_sample.argtypes = [ctypes.c_void_p, ctypes.c_float * 3, ctypes.c_float,
                                     ctypes.c_float * 3, ctypes.POINTER(SampleResult)]
        self.lib = lib

    def open(self, data, name):
        """(handle, None) or (None, message)."""
        err = ctypes.create_string_buffer(1024)
        self._keep = data
        h = self.lib.mbake_open_memory(data, len(data), name.encode(), err, len(err))
        return (h, None) if h else (None, err.value.decode("latin-1"))


def error_of_python(data, name):
    try:
        mb.open_memory(data, name)
    except mb.MbakeError as e:
        return str(e)
    return None


# ---- 1. Agreement ----
def compare_bake(c, path, samples, rng):
    data = open(path, "rb").read()
    name = os.path.basename(path)
    py = mb.open_memory(data, name)
    handle, err = c.open(data, name)
    check(handle is not None, "%s: the C++ reader opens it (%s)" % (name, err))
    if handle is None:
        return
    info = FileInfo()
    check(c.lib.mbake_info(handle, ctypes.byref(info)) == 0, name + ": mbake_info")
    h, s = py.header, py.header.settings
    same = [
        (info.version, h.version), (info.file_bytes, h.file_bytes),
        (info.content_hash, h.world.content_hash), (info.world_kind.decode(), h.world.kind),
        (info.town_seed, h.world.seed), (info.town_size, h.world.size),
        (info.latitude_deg, h.location.latitude_deg), (info.year, h.location.year),
        (info.day, h.location.day), (info.placement, s.placement), (info.spacing, s.spacing),
        (info.sector_probes, s.sector_probes), (info.probe_height, s.probe_height),
        (info.bounces, s.bounces), (tuple(info.grid_origin), (h.grid.origin_x, h.grid.origin_y)),
        (info.sectors_x, h.grid.sectors_x), (info.sector_size, h.sector_size()),
        (list(info.times)[:info.time_count], s.times), (info.sector_count, len(h.sectors)),
        (info.sector_texture_bytes, h.sector_texture_bytes()),
        (info.has_sky, int(h.has_sky())),
        (info.sky_texture_bytes, h.sky_texture_bytes() if h.has_sky() else 0),
        (info.layers, s.layers)]
    for k, (a, b) in enumerate(same):
        check(a == b, "%s: info field %d: C++ %r, Python %r" % (name, k, a, b))
    n = s.sector_probes
    layer_probes = 0
    for k in range(len(h.sectors)):
        sec = py.read_sector(k)
        check(c.lib.mbake_sector_layers(handle, k) == len(sec.layers),
              "%s: sector %d height layers" % (name, k))
        for layer, data in enumerate([sec] + sec.layers):
            tex = ctypes.create_string_buffer(h.sector_texture_bytes())
            probes = (Probe * (n * n))()
            check(c.lib.mbake_read_sector_layer(handle, k, layer, tex, len(tex), probes,
                                                n * n) == 0,
                  "%s: mbake_read_sector_layer %d %d" % (name, k, layer))
            where = "%s: sector %d layer %d" % (name, k, layer)
            check(tex.raw == data.texture, where + " texture")
            for p, q in zip(probes, data.probes):
                if (p.z, p.state, p.link_dx, p.link_dy) != (q.z, q.state, q.link_dx, q.link_dy):
                    check(False, where + " probe records")
                    break
            # The encoding scales as the C API gives them with the records: bit-equal floats.
            scales = [p.scale for p in probes]
            check(scales == [float(ctypes.c_float(m).value) for m in data.scales],
                  where + " scales")
            if layer > 0:
                layer_probes += sum(q.state != mb.PROBE_EMPTY for q in data.probes)
        # The sky sets (SKYS): the same texels and bit-equal scales.
        if h.has_sky():
            sky = ctypes.create_string_buffer(h.sky_texture_bytes())
            sky_scales = (ctypes.c_float * (n * n))()
            check(c.lib.mbake_read_sector_sky(handle, k, sky, len(sky), sky_scales, n * n) == 0,
                  "%s: mbake_read_sector_sky %d" % (name, k))
            check(sky.raw == sec.sky_texture, "%s: sector %d sky texels" % (name, k))
            check(list(sky_scales) == [float(ctypes.c_float(m).value) for m in sec.sky_scales],
                  "%s: sector %d sky scales" % (name, k))
    # Random positions over the grid (and a little beyond), hours and unit normals.
    sampler = mb.Sampler(py)
    lru = mb.Sampler(py, mb.SampleSettings(cache_sectors=2))
    worst, lit, sky_lit = 0.0, 0, 0
    x0, y0 = h.grid.origin_x, h.grid.origin_y
    w, d = h.grid.sectors_x * h.sector_size(), h.grid.sectors_y * h.sector_size()
    # Two thirds of the points near a probe (within a column spacing, within 4 m of its ground),
    # the rest anywhere over the grid and a little beyond.
    probes = []
    for k, e in enumerate(h.sectors):
        sec = py.read_sector(k)
        for layer in [sec] + sec.layers:  # points on every height layer's level too
            for q, r in enumerate(layer.probes):
                if r.state != mb.PROBE_EMPTY:
                    probes.append((x0 + (e.i * n + q % n + 0.5) * s.spacing,
                                   y0 + (e.j * n + q // n + 0.5) * s.spacing,
                                   r.z - s.probe_height))
    for k in range(samples):
        px, py_, pz = rng.choice(probes)
        if k % 3 == 2:
            px, py_ = x0 - 2 + rng.random() * (w + 4), y0 - 2 + rng.random() * (d + 4)
        else:
            px, py_ = px + rng.uniform(-1, 1) * s.spacing, py_ + rng.uniform(-1, 1) * s.spacing
        p = (px, py_, pz + rng.uniform(-4.0, 4.0))
        hour = rng.uniform(-6.0, 30.0)
        v = [rng.gauss(0, 1) for _ in range(3)]
        length = sum(x * x for x in v) ** 0.5
        nrm = [x / length for x in v]
        out = SampleResult()
        check(c.lib.mbake_sample(handle, (ctypes.c_float * 3)(*p), hour,
                                 (ctypes.c_float * 3)(*nrm), ctypes.byref(out)) == 0,
              name + ": mbake_sample")
        got = sampler.sample(p, hour, nrm)
        again = lru.sample(p, hour, nrm)
        check(again.normalized == got.normalized, name + ": the bounded cache samples alike")
        check(lru.cached_sectors() <= 2, name + ": the cache holds at most 2 sectors")
        diffs = [abs(out.normalized[i] - got.normalized[i]) for i in range(3)]
        diffs += [abs(out.basis[b][i] - got.basis[b][i]) for b in range(4) for i in range(3)]
        diffs += [abs(out.weight - got.weight), abs(out.confidence - got.confidence)]
        diffs += [abs(out.sky[i] - got.sky[i]) for i in range(3)]
        diffs += [abs(out.sky_basis[b][i] - got.sky_basis[b][i]) for b in range(4) for i in range(3)]
        sky_lit += any(x > 0.0 for x in got.sky)
        worst = max(worst, max(diffs))
        lit += got.weight > 0
    check(worst <= TOLERANCE, "%s: largest difference %.3g > %g" % (name, worst, TOLERANCE))
    check(lit > samples // 2, "%s: only %d of %d samples near probes" % (name, lit, samples))
    check(not h.has_sky() or sky_lit > samples // 2,
          "%s: only %d of %d samples with a sky set" % (name, sky_lit, samples))
    check(h.has_sky(), "%s: the bake holds the probes' sky sets (SKYS)" % name)
    print("%s: %d samples (%d with probe weight), %d sectors, %d height-layer probes, largest "
          "|Python - C++| %.3g" % (name, samples, lit, len(h.sectors), layer_probes, worst))
    return layer_probes
    c.lib.mbake_close(handle)


# ---- 2. Validation ----
def repair_crcs(b):
    """Recomputes the directory CRCs of the small sections and the header CRC (when the
    directory still parses), so that a changed field reaches the range checks. SDAT and PSCL
    keep 0 there (their blocks carry their own CRCs)."""
    try:
        header_bytes, = struct.unpack_from("<I", b, 12)
        count, = struct.unpack_from("<I", b, 24)
        if not (4 <= count <= 64) or header_bytes != 36 + 32 * count or header_bytes > len(b):
            return
        for k in range(count):
            e = 32 + 32 * k
            t, _, off, size = struct.unpack_from("<IIQQ", b, e)
            if t not in (mb.TAG_SDAT, mb.TAG_PSCL, mb.TAG_SKYS) and off + size <= len(b):
                struct.pack_into("<I", b, e + 24, zlib.crc32(bytes(b[off:off + size])))
        struct.pack_into("<I", b, header_bytes - 4, zlib.crc32(bytes(b[:header_bytes - 4])))
    except struct.error:
        pass


def scale_cases(data, info, rng):
    """Damaged PSCL blocks: raw flips (the block CRC decides) and scales set to a value out of
    range, NaN, or non-zero on an empty probe with the block CRC repaired (the range checks
    decide), and a PSCL section that is missing or of the wrong size (the directory changed)."""
    pscl = info.section(mb.TAG_PSCL)
    n2 = info.settings.sector_probes ** 2
    block = n2 * 4 + 4
    first = mb.open_memory(data, "x").read_sector(0)
    empty = [p for p, r in enumerate(first.probes) if r.state == mb.PROBE_EMPTY]
    cases = []
    for k in range(12):
        b = bytearray(data)
        at = pscl.offset + rng.randrange(pscl.bytes)
        b[at] ^= 1 << rng.randrange(8)
        cases.append(("scale-flip@%d" % at, bytes(b)))
    for k, value in enumerate([2.5, -0.25, float("nan"), 0.125, 2.0, 0.0]):
        b = bytearray(data)
        sector = rng.randrange(len(info.sectors))
        p = empty[k % len(empty)] if value == 0.125 else rng.randrange(n2)
        at = pscl.offset + sector * block
        struct.pack_into("<f", b, at + 4 * p, value)
        struct.pack_into("<I", b, at + 4 * n2, zlib.crc32(bytes(b[at:at + 4 * n2])))
        cases.append(("scale=%r@%d" % (value, p), bytes(b)))
    for label, tag_, size_delta in (("no-PSCL", mb.tag("XSCL"), 0), ("PSCL-size", None, 4)):
        b = bytearray(data)
        for k in range(len(info.sections)):
            e = 32 + 32 * k
            if struct.unpack_from("<I", b, e)[0] == mb.TAG_PSCL:
                if tag_ is not None:  # renamed to an optional unknown tag: PSCL is missing
                    struct.pack_into("<II", b, e, tag_, 0)
                else:  # PSCL takes its padding (the next section still starts where it did)
                    size, = struct.unpack_from("<Q", b, e + 16)
                    struct.pack_into("<Q", b, e + 16, size + size_delta)
        repair_crcs(b)
        cases.append((label, bytes(b)))
    return cases


def sky_cases(data, info, rng):
    """Damaged SKYS blocks: raw flips (the block CRC decides), sky scales out of range or NaN and
    texels on an empty probe with the block CRC repaired (the range checks decide), and a SKYS of
    the wrong size."""
    sky = info.section(mb.TAG_SKYS)
    if sky is None:
        return []
    n = info.settings.sector_probes
    block = info.sky_block_bytes()
    first = mb.open_memory(data, "x").read_sector(0)
    empty = [p for p, r in enumerate(first.probes) if r.state == mb.PROBE_EMPTY]
    cases = []
    for k in range(12):
        b = bytearray(data)
        at = sky.offset + rng.randrange(sky.bytes)
        b[at] ^= 1 << rng.randrange(8)
        cases.append(("sky-flip@%d" % at, bytes(b)))
    for k, value in enumerate([4.5, -0.25, float("nan"), 0.5, 4.0, "texel"]):
        b = bytearray(data)
        on_empty = value in (0.5, "texel")  # an empty probe of sector 0
        at = sky.offset + (0 if on_empty else rng.randrange(len(info.sectors))) * block
        p = empty[0] if on_empty else rng.randrange(n * n)
        if value == "texel":
            b[at + 4 * n * n + mb.sector_texel_offset(n, p % n, p // n, 1, 0) + 2] = 7
        else:
            struct.pack_into("<f", b, at + 4 * p, value)
        struct.pack_into("<I", b, at + block - 4, zlib.crc32(bytes(b[at:at + block - 4])))
        cases.append(("sky=%r@%d" % (value, p), bytes(b)))
    b = bytearray(data)
    for k in range(len(info.sections)):
        e = 32 + 32 * k
        if struct.unpack_from("<I", b, e)[0] == mb.TAG_SKYS:
            size, = struct.unpack_from("<Q", b, e + 16)
            struct.pack_into("<Q", b, e + 16, size - 4)  # the next section still starts there
    repair_crcs(b)
    cases.append(("SKYS-size", bytes(b)))
    return cases


def compare_validation(c, path, rng):
    data = open(path, "rb").read()
    info = mb.open(path).header  # the sections of the undamaged file
    small_end = info.sections[2].offset + info.sections[2].bytes  # header .. STAB
    cases = []
    for k in range(400):
        b = bytearray(data)
        at = rng.randrange(small_end)
        b[at] = rng.choice([0, 255, b[at] ^ (1 << rng.randrange(8)), rng.randrange(256)])
        if k % 4:
            repair_crcs(b)
        cases.append(("field@%d" % at, bytes(b)))
    for k in range(60):
        b = bytearray(data)
        at = rng.randrange(len(b))
        b[at] ^= 1 << rng.randrange(8)
        cases.append(("flip@%d" % at, bytes(b)))
    for cut in sorted(rng.sample(range(len(data)), 40)) + [0, 11, 31, 35]:
        cases.append(("cut@%d" % cut, data[:cut]))
    cases += scale_cases(data, info, rng)
    cases += sky_cases(data, info, rng)
    refused, before = 0, len(failures)
    for label, b in cases:
        name = "case-" + label
        py_error = error_of_python(b, name)
        if py_error is None:
            try:  # the C++ reader checks sectors on demand: so must Python, then
                mb.open_memory(b, name).verify_all_sectors()
            except mb.MbakeError as e:
                py_error = "sector: " + str(e)
        handle, c_error = c.open(b, name)
        if handle is not None:
            opened = FileInfo()
            c.lib.mbake_info(handle, ctypes.byref(opened))
            for k in range(opened.sector_count):
                if c.lib.mbake_read_sector(handle, k, None, 0, None, 0) != 0:
                    c_error = "sector: " + c.lib.mbake_error(handle).decode("latin-1")
                    break
            c.lib.mbake_close(handle)
        if py_error is not None:
            py_error = py_error.split("\0")[0]  # through C, a message ends at its first NUL
        refused += py_error is not None
        check(py_error == c_error, "%s: Python %r, C++ %r" % (label, py_error, c_error))
    print("validation: %d damaged copies, %d refused, %d with a different verdict or message"
          % (len(cases), refused, len(failures) - before))
    check(refused > len(cases) // 2, "only %d of %d damaged copies refused" % (refused, len(cases)))


# ---- 3. The documented values ----
DOCUMENTED = [
    ((-5.2, -9.1, 1.7), 9.5, (1, 0, 0), (0.0199676938, 0.0233609173, 0.0240189731)),
    ((17.1, 6.9, 2.8), 14, (0, 1, 0), (0.0959389731, 0.0846498162, 0.0754915923)),
    ((-10.6, 17.3, 3.5), 17.25, (0, -1, 0), (0.0743148178, 0.101663575, 0.0835259408)),
    ((18, 6, 2.5998497), 3, (0, 0, -1), (0.0884771049, 0.0405240133, 0.0238337461)),
]


def main():
    ap = argparse.ArgumentParser()
    for a in ("--meridian", "--lib", "--example", "--work"):
        ap.add_argument(a, required=True)
    args = ap.parse_args()
    rng = random.Random(16)
    c = CReader(args.lib)
    os.makedirs(args.work, exist_ok=True)

    sampler = mb.Sampler(mb.open(args.example))
    for p, hour, n, e in DOCUMENTED:
        got = sampler.sample(p, hour, n).normalized
        check(all(abs(got[i] - e[i]) <= TOLERANCE for i in range(3)),
              "documented value at %r: %r, expected %r" % (p, got, e))
    try:
        import numpy  # noqa: F401
        sec = mb.open(args.example).read_sector(0)
        check(sec.texture_array().shape == (3 * 16, 48, 4), "numpy view of the texture")
    except ImportError:
        print("numpy not installed: its optional view is not checked")

    town = os.path.join(args.work, "town.mbake")
    subprocess.run([args.meridian, "bake", "--scene", "town", "--size", "64", "--seed", "5",
                    "--spacing", "2.5", "--face-resolution", "8", "--threads", "2", "--quiet",
                    "--out", town], check=True)
    # The courtyard with two height layers (docs/bake-format.md, "LAYR"): the arcade under the
    # gallery and the street under the bridge hold a second probe.
    court = os.path.join(args.work, "courtyard.mbake")
    subprocess.run([args.meridian, "bake", "--scene",
                    os.path.join(os.path.dirname(args.example), "..", "courtyard", "courtyard.glb"),
                    "--layers", "2", "--sector-probes", "8", "--face-resolution", "4", "--times",
                    "9,15", "--capture-distance", "16", "--threads", "2", "--quiet",
                    "--out", court], check=True)
    compare_bake(c, args.example, 300, rng)
    compare_bake(c, town, 600, rng)
    check(compare_bake(c, court, 600, rng) > 20, "courtyard: height-layer probes")
    compare_validation(c, args.example, rng)
    if failures:
        print("%d checks failed" % len(failures))
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
