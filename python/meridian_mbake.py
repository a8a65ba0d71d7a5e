"""Reader of Meridian's .mbake bake files (format version 2), for pipeline scripts.

Written from docs/bake-format.md alone, standard library only (numpy, when installed, is used for
nothing but the optional SectorData.texture_array()). The same functions as the C++ reader
include/meridian/mbake.h: open a file or bytes, validate (every CRC and range check the C++ reader
makes; the messages are the same "NAME: what is wrong"), list sectors, decode a sector, sample a
position at an hour for a normal with the runtime's interpolation, reconstruct for a normal and
de-normalize for a light.

Every evaluation step rounds to IEEE single precision as the C++ reader (float arithmetic) does,
so results agree with it to ~1e-7 (tests/python/test_mbake_py.py checks <= 1e-6).

    import meridian_mbake as mb
    bake = mb.open("town.mbake")            # header and tables, validated
    bake.header.settings.times              # baked hours
    sector = bake.read_sector(0)            # CRC-checked, with its probes' scales (PSCL)
    mb.decode_irradiance(sector.texture[0], sector.scales[0])  # a byte of probe 0 -> E
    s = mb.Sampler(bake).sample((x, y, z), 17.5, (0, 0, 1))
    s.normalized                            # normalized irradiance (R, G, B)
    mb.denormalize(s.normalized, (1.0, 0.95, 0.9))
"""

import builtins
import math
import struct
import zlib

_builtin_open = builtins.open  # open() below is the reader's

__all__ = [
    "MbakeError", "open", "open_memory", "File", "Sampler", "SampleSettings", "Sample",
    "reconstruct", "denormalize", "decode_irradiance", "time_blend", "crc32",
]

# ---- Constants (docs/bake-format.md, "Reader limits") ----
MAGIC = b"MRDNBAKE"
VERSION = 2
FIXED_HEADER_BYTES = 32
SECTION_ENTRY_BYTES = 32
INFO_FIXED_BYTES = 148
LIGHT_RECORD_BYTES = 32
SECTOR_ENTRY_BYTES = 24
PROBE_RECORD_BYTES = 8
MAX_SECTIONS = 64
MAX_SECTOR_PROBES = 64
MAX_TIMES = 24
MAX_STRING_BYTES = 4096
MAX_SECTORS_PER_SIDE = 65536
MAX_SECTORS = 1 << 24
MAX_GRID_SIDE = 16384
MAX_GRID_TEXELS = 1 << 26
ENCODING_SQUARE = 1  # the seed's E = 2 (q / 255)^2: no longer read
ENCODING_SCALED_CUBE = 2  # E = M (q / 255)^3, M per probe in PSCL
IRRADIANCE_MAX = 2.0
SKY_SCALE_MAX = 4.0  # SKYS: the largest sky-set scale
MAX_ABS_COORDINATE = 1.0e7
DEFAULT_CACHE_SECTORS = 16
SECTION_REQUIRED = 1

PLACEMENT_NAVMESH, PLACEMENT_GRID = 0, 1
PROBE_EMPTY, PROBE_BAKED, PROBE_REPLACED = 0, 1, 2
LIGHT_SUN, LIGHT_MOON, LIGHT_STAND_IN, LIGHT_OTHER = 0, 1, 2, 3


def tag(s):
    """The u32 whose little-endian bytes spell the 4-character tag."""
    return struct.unpack("<I", s.encode("ascii"))[0]


TAG_INFO, TAG_LITE, TAG_STAB, TAG_SDAT = tag("INFO"), tag("LITE"), tag("STAB"), tag("SDAT")
TAG_WAOM, TAG_RAIN, TAG_PSCL, TAG_SKYS = tag("WAOM"), tag("RAIN"), tag("PSCL"), tag("SKYS")
TAG_LAYR = tag("LAYR")  # height layers: further probes per column (docs/bake-format.md, "LAYR")
KNOWN_TAGS = (TAG_INFO, TAG_LITE, TAG_STAB, TAG_SDAT, TAG_WAOM, TAG_RAIN, TAG_PSCL, TAG_SKYS,
              TAG_LAYR)
MAX_LAYERS = 8
LAYER_HEADER_BYTES, LAYER_ENTRY_BYTES = 16, 16
# A pixel takes a column's highest layer whose ground is at most this far above it
# (shaders/shared/probe_gi.h kProbeLayerTolerance, probeLayerCovers).
PROBE_LAYER_TOLERANCE = 0.15


def tag_name(t):
    return "".join(chr(c) if 32 <= c < 127 else "?" for c in struct.pack("<I", t))


class MbakeError(Exception):
    """A file that cannot be read; str() is "NAME: what is wrong"."""


def _fail(name, *parts):
    raise MbakeError(name + ": " + "".join(str(p) for p in parts))


def _num(v):
    """Numbers as the C++ reader prints them (%.9g for floating point)."""
    if isinstance(v, float):
        if math.isnan(v):  # C's printf shows the sign of a NaN
            return "-nan" if math.copysign(1.0, v) < 0 else "nan"
        return "%.9g" % v
    return str(v)


def crc32(data, crc=0):
    """The zlib / PNG CRC-32 (docs/bake-format.md): zlib's crc32 is that very function."""
    return zlib.crc32(data, crc) & 0xFFFFFFFF


# ---- Single precision, as the C++ reader computes ----
_F32 = struct.Struct("<f")


def f32(x):
    """x rounded to the nearest IEEE single (a float operation's result, from the exact double)."""
    return _F32.unpack(_F32.pack(x))[0]


# ---- Data types ----
class Settings:
    def __init__(self):
        self.placement = PLACEMENT_NAVMESH
        self.spacing = 2.0
        self.sector_probes = 16
        self.probe_height = 1.5
        self.face_resolution = 32
        self.capture_distance = 56.0
        self.shadow_texel = 0.25
        self.ambient = 0.0
        self.irradiance_max = IRRADIANCE_MAX
        self.encoding_curve = ENCODING_SCALED_CUBE
        self.bounces = 1
        self.basis = 0
        self.times = []
        self.layers = 1  # K: probes per column at most (LAYR; 1 without it)


class World:
    def __init__(self):
        self.kind, self.path, self.seed, self.size, self.content_hash = "town", "", 1, 200.0, 0


class Location:
    def __init__(self):
        self.latitude_deg = self.longitude_deg = self.timezone_hours = 0.0
        self.year, self.month, self.day = 2026, 6, 21


class Grid:
    def __init__(self):
        self.origin_x = self.origin_y = 0.0
        self.sectors_x = self.sectors_y = 0


class TimeLight:
    def __init__(self, hour, direction, kind, intensity_scale, sun_weight):
        self.hour, self.direction, self.kind = hour, direction, kind
        self.intensity_scale, self.sun_weight = intensity_scale, sun_weight


class Section:
    def __init__(self, tag_, flags, offset, size, crc):
        self.tag, self.flags, self.offset, self.bytes, self.crc = tag_, flags, offset, size, crc


class SectorEntry:
    def __init__(self, i, j, offset, size, crc):
        self.i, self.j, self.offset, self.bytes, self.crc = i, j, offset, size, crc


class ProbeRecord:
    def __init__(self, z, state, link_dx, link_dy):
        self.z, self.state, self.link_dx, self.link_dy = z, state, link_dx, link_dy


class Header:
    def __init__(self):
        self.version = VERSION
        self.file_bytes = 0
        self.header_bytes = 0
        self.settings = Settings()
        self.world = World()
        self.location = Location()
        self.grid = Grid()
        self.lights = []
        self.sections = []
        self.sectors = []  # sorted by (j, i)
        self._index = {}
        self.layer_sectors = {}  # (i, j) -> (extra layers, first block) from LAYR's table
        self.layer_data_offset = 0

    def time_count(self):
        return len(self.settings.times)

    def sector_size(self):
        return f32(self.settings.spacing * self.settings.sector_probes)

    def sector_texture_bytes(self):
        n = self.settings.sector_probes
        return 3 * n * n * self.time_count() * 4

    def sector_bytes(self):
        n = self.settings.sector_probes
        return self.sector_texture_bytes() + n * n * PROBE_RECORD_BYTES

    def scale_block_bytes(self):
        """One sector's block of PSCL: N * N f32 scales, then the CRC-32 of those bytes."""
        n = self.settings.sector_probes
        return n * n * 4 + 4

    def layer_block_bytes(self):
        """One LAYR block: a sector block, N * N f32 scales, the CRC-32 of both."""
        n = self.settings.sector_probes
        return self.sector_bytes() + n * n * 4 + 4

    def sky_texture_bytes(self):
        n = self.settings.sector_probes
        return 3 * n * n * 4

    def sky_block_bytes(self):
        """One sector's block of SKYS: N * N f32 sky scales, (3N) x N RGBA8 sky texels, then the
        CRC-32 of those bytes."""
        n = self.settings.sector_probes
        return n * n * 4 + self.sky_texture_bytes() + 4

    def has_sky(self):
        return self.section(TAG_SKYS) is not None

    def section(self, t):
        for s in self.sections:
            if s.tag == t:
                return s
        return None

    def find_sector(self, i, j):
        """Index into `sectors`, or -1 when sector (i, j) is not stored."""
        return self._index.get((i, j), -1)


def sector_texel_offset(n, u, v, c, t):
    """Byte offset of texel (probe u, v; colour channel c; time t): docs/bake-format.md "SDAT"."""
    return ((t * n + v) * (3 * n) + u * 3 + c) * 4


class SectorData:
    def __init__(self, i, j, texture, probes, n):
        self.i, self.j, self.texture, self.probes, self._n = i, j, texture, probes, n
        self.scales = []  # N * N: each probe's encoding scale M (PSCL), 0 when empty
        self.layers = []  # extra height layers 1, 2, ... (LAYR), each a SectorData (no sky set)
        # The sky set (SKYS; empty when the file has none): N * N sky scales and (3N) x N RGBA8
        # texels laid out as one baked time of `texture`.
        self.sky_scales = []
        self.sky_texture = b""

    def has_sky(self):
        return bool(self.sky_scales)

    def texture_array(self):
        """The texture as a numpy array (T N, 3N, 4) of uint8; needs numpy."""
        import numpy as np
        return np.frombuffer(self.texture, dtype=np.uint8).reshape(-1, 3 * self._n, 4)


class HeightGrid:
    def __init__(self):
        self.width = self.height = self.channels = 0
        self.origin_x = self.origin_y = 0.0
        self.texel_size = 1.0
        self.min_z = 0.0
        self.values = []


# ---- Little-endian reads, bounds-checked, naming the field ----
class _Bytes:
    def __init__(self, data, name, base):
        self.data, self.name, self.base, self.pos = data, name, base, 0

    def left(self):
        return len(self.data) - self.pos

    def _take(self, n, field):
        if self.left() < n:
            _fail(self.name, "truncated: ", field, " needs ", n, " bytes at offset ",
                  self.base + self.pos, ", only ", self.left(), " there")
        b = self.data[self.pos:self.pos + n]
        self.pos += n
        return b

    def u8(self, f):
        return self._take(1, f)[0]

    def u32(self, f):
        return struct.unpack("<I", self._take(4, f))[0]

    def i32(self, f):
        return struct.unpack("<i", self._take(4, f))[0]

    def u64(self, f):
        return struct.unpack("<Q", self._take(8, f))[0]

    def f32(self, f):
        return struct.unpack("<f", self._take(4, f))[0]

    def f64(self, f):
        return struct.unpack("<d", self._take(8, f))[0]

    def str(self, n, f):
        return bytes(self._take(n, f)).decode("latin-1")


def _days_in_month(y, m):
    leap = (y % 4 == 0 and y % 100 != 0) or y % 400 == 0
    return 29 if m == 2 and leap else (31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31)[m - 1]


def _check_range(name, field, v, lo, hi, unit=""):
    if not (lo <= v <= hi):  # false for NaN too
        _fail(name, field, " ", _num(float(v)), " is out of range [", _num(float(lo)), ", ",
              _num(float(hi)), "]", unit)


def validate_settings(s, name):
    """The range and consistency checks of mbake.h validateSettings."""
    if not (s.spacing > 0.0) or not (s.spacing <= 1000.0):
        _fail(name, "spacing ", _num(s.spacing), " is out of range (0, 1000] m")
    _check_range(name, "probes per sector side", s.sector_probes, 1, MAX_SECTOR_PROBES)
    _check_range(name, "probe height", s.probe_height, 0.0, 100.0, " m")
    _check_range(name, "face resolution", s.face_resolution, 1, 256)
    if not (s.capture_distance > 0.0) or not math.isfinite(s.capture_distance):
        _fail(name, "capture distance ", _num(s.capture_distance),
              " must be a positive number of metres")
    if not (s.shadow_texel > 0.0) or not math.isfinite(s.shadow_texel):
        _fail(name, "shadow texel ", _num(s.shadow_texel), " must be a positive number of metres")
    if not math.isfinite(s.ambient) or s.ambient < 0.0:
        _fail(name, "ambient ", _num(s.ambient), " must be a number >= 0")
    if s.irradiance_max != IRRADIANCE_MAX or s.encoding_curve != ENCODING_SCALED_CUBE:
        _fail(name, "unsupported irradiance encoding (range ", _num(s.irradiance_max), ", curve ",
              s.encoding_curve, "); this reader reads range 2, curve 2")
    _check_range(name, "bounces", s.bounces, 1, 16)
    if s.basis > 1:
        _fail(name, "unknown basis ", s.basis, " (0 seed, 1 SH L1)")
    if not s.times:
        _fail(name, "no baked times")
    if len(s.times) > MAX_TIMES:
        _fail(name, len(s.times), " baked times, at most ", MAX_TIMES)
    for i, t in enumerate(s.times):
        if not (0.0 <= t < 24.0):
            _fail(name, "baked time ", _num(t), " is outside [0, 24) hours")
        if i > 0 and not (t > s.times[i - 1]):
            _fail(name, "baked times must be sorted and distinct (", _num(t), " after ",
                  _num(s.times[i - 1]), ")")


def validate_identity(w, loc, g, s, name):
    """mbake.h validateIdentity: world kind and path, place and date, grid."""
    if w.kind not in ("town", "gltf"):
        _fail(name, "unknown world kind '", w.kind, "'")
    if w.kind == "town":
        _check_range(name, "town size", w.size, 1.0, 100000.0, " m")
        if w.path:
            _fail(name, "a town has no world path")
    elif not w.path:
        _fail(name, "a glTF world needs its path")
    _check_range(name, "latitude", loc.latitude_deg, -90.0, 90.0, " degrees")
    _check_range(name, "longitude", loc.longitude_deg, -180.0, 180.0, " degrees")
    _check_range(name, "time zone", loc.timezone_hours, -14.0, 14.0, " hours")
    _check_range(name, "year", loc.year, 1, 9999)
    _check_range(name, "month", loc.month, 1, 12)
    _check_range(name, "day", loc.day, 1, _days_in_month(loc.year, loc.month))
    _check_range(name, "grid origin x", g.origin_x, -MAX_ABS_COORDINATE, MAX_ABS_COORDINATE, " m")
    _check_range(name, "grid origin y", g.origin_y, -MAX_ABS_COORDINATE, MAX_ABS_COORDINATE, " m")
    _check_range(name, "sectors in x", g.sectors_x, 1, MAX_SECTORS_PER_SIDE)
    _check_range(name, "sectors in y", g.sectors_y, 1, MAX_SECTORS_PER_SIDE)
    # C++: double(max(sectorsX, sectorsY)) * N * spacing, left to right in double.
    extent = float(max(g.sectors_x, g.sectors_y)) * s.sector_probes * s.spacing
    _check_range(name, "grid extent", extent, 0.0, 2.0 * MAX_ABS_COORDINATE, " m")


def validate_light(l, hour, name):
    if l.hour != hour:
        _fail(name, "main light of ", _num(hour), " h is recorded for ", _num(l.hour), " h")
    d = l.direction
    len2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
    if not (abs(len2 - 1.0) < 1e-3):
        _fail(name, "main light of ", _num(hour), " h: direction is not a unit vector")
    if l.kind > LIGHT_OTHER:
        _fail(name, "main light of ", _num(hour), " h: unknown kind ", l.kind)
    _check_range(name, "main light intensity scale", l.intensity_scale, 0.0, 1.0)
    _check_range(name, "main light sun weight", l.sun_weight, 0.0, 1.0)


# ---- The file ----
def open(path):  # noqa: A001 (the reader's verb, as mbake::File::open)
    """Opens and validates a bake file: header, directory, INFO, LITE, STAB and their CRCs, and
    the size of PSCL (its blocks are checked with their sectors)."""
    try:
        with _builtin_open(path, "rb") as f:
            data = f.read()
    except IsADirectoryError:
        _fail(str(path), "cannot read (not a regular file?)")
    except OSError:
        _fail(str(path), "cannot open")
    return File(data, str(path))


def open_memory(data, name):
    """Like open(), over bytes in memory; `name` names them in messages."""
    return File(bytes(data), name)


class File:
    def __init__(self, data, name):
        self.data = memoryview(data)
        self.name = name
        self.header = Header()
        self._parse()

    # -- the header, the directory and the small sections --
    def _parse(self):
        nm, h, data = self.name, self.header, self.data
        h.file_bytes = len(data)
        if h.file_bytes == 0:
            _fail(nm, "empty file (not a Meridian bake file)")
        first = min(h.file_bytes, FIXED_HEADER_BYTES)
        k = min(first, 8)
        if bytes(data[:k]) != MAGIC[:k]:
            _fail(nm, 'not a Meridian bake file (bad magic; expected "MRDNBAKE")')
        if first < 12:
            _fail(nm, "truncated: ", h.file_bytes, " bytes, the magic and version alone are 12")
        fr = _Bytes(data[:first], nm, 0)
        fr.str(8, "magic")
        h.version = fr.u32("version")
        if h.version == 1:
            _fail(nm, "re-bake: version 1 is no longer read (this reader reads version ",
                  VERSION, ")")
        if h.version != VERSION:
            _fail(nm, "unsupported bake file version ", h.version,
                  " (this reader reads version ", VERSION, ")")
        if first < FIXED_HEADER_BYTES:
            _fail(nm, "truncated: ", h.file_bytes, " bytes, the fixed header alone is ",
                  FIXED_HEADER_BYTES)
        h.header_bytes = fr.u32("header size")
        declared = fr.u64("file size")
        count = fr.u32("section count")
        fr.u32("reserved")
        if count < 4 or count > MAX_SECTIONS:
            _fail(nm, "section count ", count, " is out of range [4, ", MAX_SECTIONS, "]")
        if h.header_bytes != FIXED_HEADER_BYTES + count * SECTION_ENTRY_BYTES + 4:
            _fail(nm, "header size ", h.header_bytes, " does not match ", count, " sections")
        if declared != h.file_bytes:
            if declared > h.file_bytes:
                _fail(nm, "truncated: the header says ", declared, " bytes, the file has ",
                      h.file_bytes)
            _fail(nm, h.file_bytes - declared, " unexpected bytes after the end of the bake (",
                  declared, " bytes)")
        if h.file_bytes < h.header_bytes:
            _fail(nm, "truncated: the header needs ", h.header_bytes, " bytes, the file has ",
                  h.file_bytes)
        head = data[:h.header_bytes]
        stored = struct.unpack("<I", head[h.header_bytes - 4:])[0]
        crc = crc32(head[:h.header_bytes - 4])
        if crc != stored:
            _fail(nm, "header is corrupt: CRC-32 %08x, stored %08x" % (crc, stored))
        self._parse_directory(head, count)
        info, lights, table = h.sections[0], h.sections[1], h.sections[2]
        small_max = INFO_FIXED_BYTES + 4 * MAX_TIMES + 2 * MAX_STRING_BYTES
        if info.bytes > small_max:
            _fail(nm, "section INFO is too large (", info.bytes, " bytes)")
        self._parse_info(self._read_section(info), info)
        if lights.bytes != h.time_count() * LIGHT_RECORD_BYTES:
            _fail(nm, "section LITE has ", lights.bytes, " bytes, ",
                  h.time_count() * LIGHT_RECORD_BYTES, " expected for ", h.time_count(),
                  " baked times")
        self._parse_lights(self._read_section(lights), lights)
        if table.bytes % SECTOR_ENTRY_BYTES != 0 or table.bytes // SECTOR_ENTRY_BYTES > MAX_SECTORS:
            _fail(nm, "section STAB has ", table.bytes, " bytes, not a valid sector table")
        self._parse_sector_table(self._read_section(table), table)
        # The scaled encoding's per-probe scales: one block per stored sector, in table order.
        scales = h.section(TAG_PSCL)
        if scales is None:
            _fail(nm, "section PSCL (the probes' encoding scales) is missing")
        scale_bytes = len(h.sectors) * h.scale_block_bytes()
        if scales.bytes != scale_bytes:
            _fail(nm, "section PSCL has ", scales.bytes, " bytes, ", scale_bytes,
                  " expected for ", len(h.sectors), " sectors")
        sky = h.section(TAG_SKYS)
        if sky is not None and sky.bytes != len(h.sectors) * h.sky_block_bytes():
            _fail(nm, "section SKYS has ", sky.bytes, " bytes, ",
                  len(h.sectors) * h.sky_block_bytes(), " expected for ", len(h.sectors),
                  " sectors")
        layers = h.section(TAG_LAYR)
        if layers is not None:
            self._parse_layers(layers)

    def _parse_layers(self, s):
        """LAYR's header and table (docs/bake-format.md, "LAYR")."""
        h = self.header
        what = self.name + ": section LAYR"
        if s.crc != 0:
            _fail(what, "has directory CRC ", s.crc, ", 0 expected (see its table)")
        if s.bytes < LAYER_HEADER_BYTES:
            _fail(what, "truncated: ", s.bytes, " bytes")
        r = _Bytes(self.data[s.offset:s.offset + LAYER_HEADER_BYTES], what, s.offset)
        k, count, blocks, table_crc = (r.u32("layers per column"), r.u32("sectors with layers"),
                                       r.u32("layer blocks"), r.u32("table CRC"))
        _check_range(what, "layers per column", k, 2, MAX_LAYERS)
        h.settings.layers = k
        if count > len(h.sectors):
            _fail(what, count, " sectors with layers, the file stores ", len(h.sectors))
        table_bytes = count * LAYER_ENTRY_BYTES
        expected = LAYER_HEADER_BYTES + table_bytes + blocks * h.layer_block_bytes()
        if blocks > count * (MAX_LAYERS - 1) or s.bytes != expected:
            _fail(what, "has ", s.bytes, " bytes, ", expected, " expected for ", count,
                  " sectors and ", blocks, " layer blocks")
        at = s.offset + LAYER_HEADER_BYTES
        table = self.data[at:at + table_bytes]
        crc = crc32(table)
        if crc != table_crc:
            _fail(what, "table is corrupt: CRC-32 %08x, stored %08x" % (crc, table_crc))
        t = _Bytes(table, what, at)
        nxt, prev = 0, None
        for _ in range(count):
            i, j, extra, first = t.i32("sector index"), t.i32("sector index"), t.u32(
                "sector layers"), t.u32("first block")
            where = "sector (%d, %d)" % (i, j)
            if h.find_sector(i, j) < 0:
                _fail(what, where, " has layers but is not stored")
            if prev is not None and not (prev[1] < j or (prev[1] == j and prev[0] < i)):
                _fail(what, "table is not sorted by (j, i) at ", where)
            if not (1 <= extra < k):
                _fail(what, where, ": ", extra, " extra layers, 1..", k - 1, " expected")
            if first != nxt:
                _fail(what, where, ": first block ", first, ", ", nxt, " expected")
            h.layer_sectors[(i, j)] = (extra, first)
            nxt += extra
            prev = (i, j)
        if nxt != blocks:
            _fail(what, "the table names ", nxt, " layer blocks, the header ", blocks)
        h.layer_data_offset = at + table_bytes

    def _parse_directory(self, head, count):
        nm, h = self.name, self.header
        dr = _Bytes(head[FIXED_HEADER_BYTES:h.header_bytes - 4], nm, FIXED_HEADER_BYTES)
        expected = (h.header_bytes + 7) & ~7
        for _ in range(count):
            s = Section(dr.u32("section tag"), dr.u32("section flags"), dr.u64("section offset"),
                        dr.u64("section size"), dr.u32("section CRC"))
            dr.u32("reserved")
            t = tag_name(s.tag)
            if s.flags & ~SECTION_REQUIRED:
                _fail(nm, "section ", t, ": unknown flags ", s.flags)
            if any(o.tag == s.tag for o in h.sections):
                _fail(nm, "section ", t, " appears twice")
            if s.offset != expected:
                _fail(nm, "section ", t, " starts at ", s.offset, ", ", expected, " expected")
            if s.bytes > h.file_bytes - min(h.file_bytes, s.offset):
                _fail(nm, "truncated: section ", t, " needs ", s.bytes, " bytes at offset ",
                      s.offset, ", the file has ", h.file_bytes)
            if s.tag not in KNOWN_TAGS and (s.flags & SECTION_REQUIRED):
                _fail(nm, "section ", t, " is required but not understood by this reader")
            expected = (s.offset + s.bytes + 7) & ~7
            h.sections.append(s)
        end = h.sections[-1].offset + h.sections[-1].bytes
        if end != h.file_bytes:
            _fail(nm, "the sections end at byte ", end, ", the file has ", h.file_bytes)
        for k, want in enumerate((TAG_INFO, TAG_LITE, TAG_STAB, TAG_SDAT)):
            if h.sections[k].tag != want:
                _fail(nm, "section ", k, " is ", tag_name(h.sections[k].tag), ", ",
                      tag_name(want), " expected")

    def _read_section(self, s):
        b = self.data[s.offset:s.offset + s.bytes]
        crc = crc32(b)
        if crc != s.crc:
            _fail(self.name, "section %s is corrupt: CRC-32 %08x, the directory says %08x"
                  % (tag_name(s.tag), crc, s.crc))
        return b

    def _parse_info(self, b, s):
        nm, h = self.name, self.header
        r = _Bytes(b, nm, s.offset)
        w, loc, st, g = h.world, h.location, h.settings, h.grid
        w.content_hash = r.u64("content hash")
        w.seed = r.u32("town seed")
        w.size = r.f32("town size")
        loc.latitude_deg = r.f64("latitude")
        loc.longitude_deg = r.f64("longitude")
        loc.timezone_hours = r.f64("time zone")
        loc.year = r.i32("year")
        loc.month = r.i32("month")
        loc.day = r.i32("day")
        placement = r.u32("placement")
        if placement > PLACEMENT_GRID:
            _fail(nm, "unknown placement ", placement)
        st.placement = placement
        st.spacing = r.f32("spacing")
        st.sector_probes = r.u32("probes per sector")
        st.probe_height = r.f32("probe height")
        st.face_resolution = r.u32("face resolution")
        st.capture_distance = r.f32("capture distance")
        st.shadow_texel = r.f32("shadow texel")
        st.ambient = r.f32("ambient")
        st.irradiance_max = r.f32("irradiance range")
        st.encoding_curve = r.u32("encoding curve")
        st.bounces = r.u32("bounces")
        st.basis = r.u32("basis")
        g.origin_x = r.f32("grid origin x")
        g.origin_y = r.f32("grid origin y")
        g.sectors_x = r.u32("sectors in x")
        g.sectors_y = r.u32("sectors in y")
        times = r.u32("time count")
        kind_len = r.u32("kind length")
        path_len = r.u32("path length")
        for _ in range(5):
            r.u32("reserved")
        if times > MAX_TIMES:
            _fail(nm, times, " baked times, at most ", MAX_TIMES)
        if kind_len > MAX_STRING_BYTES or path_len > MAX_STRING_BYTES:
            _fail(nm, "world kind or path length out of range")
        st.times = [r.f32("baked time") for _ in range(times)]
        w.kind = r.str(kind_len, "world kind")
        w.path = r.str(path_len, "world path")
        if r.left() != 0:
            _fail(nm, "section INFO has ", r.left(), " bytes too many")
        validate_settings(st, nm)
        validate_identity(w, loc, g, st, nm)

    def _parse_lights(self, b, s):
        h = self.header
        r = _Bytes(b, self.name, s.offset)
        for t in range(h.time_count()):
            hour = r.f32("light hour")
            d = (r.f32("light direction"), r.f32("light direction"), r.f32("light direction"))
            l = TimeLight(hour, d, r.u32("light kind"), r.f32("light intensity scale"),
                          r.f32("light sun weight"))
            r.u32("reserved")
            validate_light(l, h.settings.times[t], self.name)
            h.lights.append(l)

    def _parse_sector_table(self, b, s):
        nm, h = self.name, self.header
        count = len(b) // SECTOR_ENTRY_BYTES
        if count > h.grid.sectors_x * h.grid.sectors_y:
            _fail(nm, count, " sectors in a ", h.grid.sectors_x, " x ", h.grid.sectors_y, " grid")
        data = h.sections[3]
        block = h.sector_bytes()
        if data.bytes != count * block:
            _fail(nm, "section SDAT has ", data.bytes, " bytes, ", count * block,
                  " expected for ", count, " sectors")
        r = _Bytes(b, nm, s.offset)
        for k in range(count):
            e = SectorEntry(r.i32("sector index"), r.i32("sector index"), r.u64("sector offset"),
                            r.u32("sector size"), r.u32("sector CRC"))
            if e.i < 0 or e.j < 0 or e.i >= h.grid.sectors_x or e.j >= h.grid.sectors_y:
                _fail(nm, "sector (", e.i, ", ", e.j, ") is outside the ", h.grid.sectors_x,
                      " x ", h.grid.sectors_y, " grid")
            if k > 0:
                p = h.sectors[k - 1]
                if not (p.j < e.j or (p.j == e.j and p.i < e.i)):
                    _fail(nm, "sector table is not sorted by (j, i) at (", e.i, ", ", e.j, ")")
            if e.bytes != block:
                _fail(nm, "sector (", e.i, ", ", e.j, ") has ", e.bytes, " bytes, ", block,
                      " expected")
            if e.offset != data.offset + k * block:
                _fail(nm, "sector (", e.i, ", ", e.j, ") starts at ", e.offset, ", ",
                      data.offset + k * block, " expected")
            h.sectors.append(e)
            h._index[(e.i, e.j)] = k

    # -- sectors and maps --
    def read_sector(self, index):
        """Sector `index` (into header.sectors), CRC-checked and validated."""
        nm, h = self.name, self.header
        if not (0 <= index < len(h.sectors)):
            _fail(nm, "sector ", index, " does not exist (", len(h.sectors), " sectors)")
        e = h.sectors[index]
        b = self.data[e.offset:e.offset + e.bytes]
        where = "sector (%d, %d)" % (e.i, e.j)
        crc = crc32(b)
        if crc != e.crc:
            _fail(nm, where, ": is corrupt: CRC-32 %08x, the table says %08x" % (crc, e.crc))
        out = self._decode_records(b, e.offset, where, e.i, e.j, 0)
        self._read_scales(index, out)
        if h.has_sky():
            self._read_sky(index, out)
        self._read_layers(out)
        return out

    def _read_layers(self, out):
        """The extra height layers of sector `out` (LAYR blocks), each CRC-checked."""
        nm, h = self.name, self.header
        entry = h.layer_sectors.get((out.i, out.j))
        if entry is None:
            return
        extra, first = entry
        size, n = h.layer_block_bytes(), h.settings.sector_probes
        for l in range(extra):
            at = h.layer_data_offset + (first + l) * size
            block = self.data[at:at + size]
            where = "sector (%d, %d) layer %d" % (out.i, out.j, l + 1)
            stored = struct.unpack("<I", block[size - 4:])[0]
            crc = crc32(block[:size - 4])
            if crc != stored:
                _fail(nm, where, ": is corrupt: CRC-32 %08x, stored %08x" % (crc, stored))
            layer = self._decode_records(block[:h.sector_bytes()], at, where, out.i, out.j, l + 1)
            r = _Bytes(block[h.sector_bytes():size - 4], nm, at + h.sector_bytes())
            layer.scales = [r.f32("probe scale") for _ in range(n * n)]
            self._check_scales(where + " scales", layer)
            out.layers.append(layer)

    def _decode_records(self, b, base, where, si, sj, layer):
        """The texture and probe records of a sector block (layer 0) or a LAYR block (layer > 0,
        whose probes are never replaced)."""
        nm, h = self.name, self.header
        e_i, e_j = si, sj
        n = h.settings.sector_probes
        tex = h.sector_texture_bytes()
        r = _Bytes(b[tex:], nm, base + tex)
        columns_x, columns_y = h.grid.sectors_x * n, h.grid.sectors_y * n
        probes = []
        for p in range(n * n):
            z = r.f32("probe height")
            state = r.u8("probe state")
            dx = struct.unpack("<b", bytes([r.u8("probe link")]))[0]
            dy = struct.unpack("<b", bytes([r.u8("probe link")]))[0]
            reserved = r.u8("probe reserved byte")
            probe = "%s probe %d" % (where, p)
            if state > PROBE_REPLACED:
                _fail(nm, probe, ": unknown state ", state)
            if layer > 0 and state == PROBE_REPLACED:
                _fail(nm, probe, ": a probe of an extra layer is never replaced")
            if reserved != 0:
                _fail(nm, probe, ": reserved byte is ", reserved, ", not 0")
            if not math.isfinite(z) or abs(z) > MAX_ABS_COORDINATE:
                _fail(nm, probe, ": height ", _num(z), " is out of range")
            if state == PROBE_EMPTY and (z != 0.0 or dx or dy):
                _fail(nm, probe, ": an empty probe has height and link 0")
            if state != PROBE_REPLACED and (dx or dy):
                _fail(nm, probe, ": only a replaced probe has a link")
            if state == PROBE_REPLACED:
                if dx == 0 and dy == 0:
                    _fail(nm, probe, ": replaced probe links to itself")
                gx, gy = e_i * n + p % n + dx, e_j * n + p // n + dy
                if gx < 0 or gy < 0 or gx >= columns_x or gy >= columns_y:
                    _fail(nm, probe, ": link (", dx, ", ", dy, ") points outside the grid")
            probes.append(ProbeRecord(z, state, dx, dy))
        return SectorData(e_i, e_j, bytes(b[:tex]), probes, n)

    def _read_sky(self, index, out):
        """Sector `index`'s block of SKYS (docs/bake-format.md, "SKYS"): N * N sky scales, the
        sky texels and their CRC; a scale is in [0, 4], an empty probe has scale 0 and zero
        texels."""
        nm, h = self.name, self.header
        n = h.settings.sector_probes
        size = h.sky_block_bytes()
        at = h.section(TAG_SKYS).offset + index * size
        block = self.data[at:at + size]
        e = h.sectors[index]
        where = "sector (%d, %d) sky set" % (e.i, e.j)
        r = _Bytes(block, nm, at)
        scales = [r.f32("sky scale") for _ in out.probes]
        texture = bytes(block[n * n * 4:n * n * 4 + h.sky_texture_bytes()])
        stored = struct.unpack_from("<I", block, size - 4)[0]
        crc = crc32(block[:size - 4])
        if crc != stored:
            _fail(nm, where, ": is corrupt: CRC-32 %08x, stored %08x" % (crc, stored))
        for p, m in enumerate(scales):
            probe = "%s: probe %d" % (where, p)
            if not (0.0 <= m <= SKY_SCALE_MAX):
                _fail(nm, probe, ": sky scale ", _num(m), " is outside [0, ", _num(SKY_SCALE_MAX),
                      "]")
            if out.probes[p].state == PROBE_EMPTY:
                u, v = p % n, p // n
                texels = any(texture[sector_texel_offset(n, u, v, c, 0) + i]
                             for c in range(3) for i in range(4))
                if m != 0.0 or texels:
                    _fail(nm, probe, ": an empty probe has sky scale 0 and zero sky texels")
        out.sky_scales, out.sky_texture = scales, texture

    def decode_sky(self, sector, u, v):
        """Probe (u, v)'s sky set: 4 (R, G, B) irradiances from a sky of unit radiance / pi
        (zero when the file has none)."""
        n = self.header.settings.sector_probes
        if not sector.has_sky():
            return [(0.0, 0.0, 0.0)] * 4
        scale = sector.sky_scales[v * n + u]
        return [tuple(decode_irradiance(sector.sky_texture[sector_texel_offset(n, u, v, c, 0) + i],
                                        scale) for c in range(3)) for i in range(4)]

    def _read_scales(self, index, out):
        """Sector `index`'s block of PSCL (docs/bake-format.md, "PSCL"): N * N scales and their
        CRC; a scale is in [0, irradiance_max] (so not NaN) and 0 for an empty probe."""
        nm, h = self.name, self.header
        size = h.scale_block_bytes()
        at = h.section(TAG_PSCL).offset + index * size
        block = self.data[at:at + size]
        e = h.sectors[index]
        where = "sector (%d, %d) scales" % (e.i, e.j)
        r = _Bytes(block, nm, at)
        out.scales = [r.f32("probe scale") for _ in out.probes]
        stored = r.u32("scale CRC")
        crc = crc32(block[:size - 4])
        if crc != stored:
            _fail(nm, where, ": are corrupt: CRC-32 %08x, stored %08x" % (crc, stored))
        self._check_scales(where, out)

    def _check_scales(self, where, out):
        nm, h = self.name, self.header
        top = h.settings.irradiance_max
        for p, m in enumerate(out.scales):
            probe = "%s: probe %d" % (where, p)
            if not (0.0 <= m <= top):
                _fail(nm, probe, ": scale ", _num(m), " is outside [0, ", _num(top), "]")
            if out.probes[p].state == PROBE_EMPTY and m != 0.0:
                _fail(nm, probe, ": an empty probe has scale 0")

    def verify_all_sectors(self):
        """Checks every sector's CRC and records (one sector in memory at a time)."""
        for i in range(len(self.header.sectors)):
            self.read_sector(i)

    def read_grid(self, t):
        """A height map section (TAG_WAOM, TAG_RAIN) as a HeightGrid, or None when absent."""
        s = self.header.section(t)
        if s is None:
            return None
        b = self._read_section(s)
        what = self.name + ": section " + tag_name(t)
        r = _Bytes(b, what, s.offset)
        g = HeightGrid()
        g.width, g.height, g.channels = r.u32("width"), r.u32("height"), r.u32("channels")
        g.origin_x, g.origin_y = r.f32("origin x"), r.f32("origin y")
        g.texel_size, g.min_z = r.f32("texel size"), r.f32("minimum height")
        r.u32("reserved")
        _check_range(what, "width", g.width, 1, MAX_GRID_SIDE)
        _check_range(what, "height", g.height, 1, MAX_GRID_SIDE)
        _check_range(what, "channels", g.channels, 1, 4)
        _check_range(what, "origin x", g.origin_x, -MAX_ABS_COORDINATE, MAX_ABS_COORDINATE)
        _check_range(what, "origin y", g.origin_y, -MAX_ABS_COORDINATE, MAX_ABS_COORDINATE)
        _check_range(what, "texel size", g.texel_size, 1e-3, 1e4, " m")
        _check_range(what, "minimum height", g.min_z, -MAX_ABS_COORDINATE, MAX_ABS_COORDINATE)
        count = g.width * g.height * g.channels
        if count > MAX_GRID_TEXELS:
            _fail(what, "too many texels")
        if r.left() != count * 4:
            _fail(what, "holds ", r.left(), " bytes of values, ", count * 4, " expected")
        g.values = list(struct.unpack("<%df" % count, r._take(count * 4, "height")))
        for i, v in enumerate(g.values):
            if not math.isfinite(v):
                _fail(what, "height ", i, " is not finite")
        return g


# ---- Evaluation (docs/bake-format.md, "Evaluating a probe") ----
def decode_irradiance(q, scale):
    """Byte q of a probe of scale M -> normalized irradiance, E = M (q / 255)^3
    (docs/bake-format.md, "What a value means"), in single precision as the C++ reader
    (encoding.h decodeIrradianceScaledUnorm: u = q / 255 rounded, then ((M u) u) u)."""
    u = f32(q / 255.0)
    return f32(f32(f32(scale * u) * u) * u)


def time_blend(times, hour):
    """(lo, hi, t): the baked times around `hour` and the weight of hi (encoding.h timeBlend)."""
    count = len(times)
    if count <= 1:
        return 0, 0, 0.0
    hour = f32(hour)
    h = f32(hour - 24.0 * math.floor(hour / 24.0))
    if h >= 24.0:
        h = 0.0
    lo = -1
    for i, t in enumerate(times):
        if t <= h:
            lo = i
    if lo < 0 or lo == count - 1:
        rlo, rhi = count - 1, 0
        span = f32(times[0] + 24.0 - times[count - 1])
        since = f32(h - times[count - 1])
        if since < 0.0:
            since = f32(since + 24.0)
    else:
        rlo, rhi = lo, lo + 1
        span = f32(times[lo + 1] - times[lo])
        since = f32(h - times[lo])
    t = min(max(f32(since / span), 0.0), 1.0) if span > 0.0 else 0.0
    return rlo, rhi, t


# The 4 basis directions (shaders/shared/basis.h, docs/probe-basis.md), as single floats.
BASIS = tuple(tuple(f32(c) for c in d) for d in (
    (0.81649658, 0.0, 0.57735027), (-0.40824829, 0.70710678, 0.57735027),
    (-0.40824829, -0.70710678, 0.57735027), (0.0, 0.0, -1.0)))


def _dot3(a, b):
    return f32(f32(f32(a[0] * b[0]) + f32(a[1] * b[1])) + f32(a[2] * b[2]))


def basis_weights(n):
    """w_i = max(n . b_i, 0)^2 / sum_j (basis.h basisWeights)."""
    w = [max(_dot3(n, b), 0.0) for b in BASIS]
    w = [f32(x * x) for x in w]
    total = f32(f32(f32(w[0] + w[1]) + w[2]) + w[3])
    d = max(total, f32(1e-8))
    return [f32(x / d) for x in w]


BASIS_SEED, BASIS_SH1 = 0, 1


def _unit(normal):
    """The sampler's normal made unit in f32 as mbake.h does (SH L1 is linear in n)."""
    n = tuple(f32(c) for c in normal)
    nl = f32(math.sqrt(f32(f32(f32(n[0] * n[0]) + f32(n[1] * n[1])) + f32(n[2] * n[2]))))
    ns = f32(1.0 / nl) if nl > 0.0 else 0.0
    return tuple(f32(c * ns) for c in n)


def basis_weights_sh1(n):
    """SH L1: the linear function through the 4 values (basis.h basisWeightsSh1)."""
    m = f32(f32(1.0 - f32(f32(1.7320508) * n[2])) * f32(0.36602540))
    mi = f32(m * f32(0.57735027))
    return [f32(_dot3(n, b) + mi) for b in BASIS[:3]] + [m]


def reconstruct(normal, basis, kind=BASIS_SEED):
    """Irradiance for a unit normal from the 4 basis irradiances basis[i] = (R, G, B) of the
    file's basis `kind` (INFO basis; basis.h reconstructIrradianceFor)."""
    n = tuple(f32(c) for c in normal)
    w = basis_weights_sh1(n) if kind == BASIS_SH1 else basis_weights(n)
    out = []
    for c in range(3):
        acc = f32(w[0] * basis[0][c])
        for i in (1, 2, 3):
            acc = f32(acc + f32(w[i] * basis[i][c]))
        out.append(max(acc, 0.0) if kind == BASIS_SH1 else acc)
    return tuple(out)


def denormalize(normalized, light):
    """irradiance = normalized x light (the main light's RGB colour x intensity)."""
    return tuple(f32(normalized[c] * light[c]) for c in range(3))


class SampleSettings:
    """The renderer's defaults (mbake.h SampleSettings)."""

    def __init__(self, height_fade_start=3.0, height_fade_end=8.0, confidence_scale=2.0,
                 neutral=(0.06, 0.06, 0.06), cache_sectors=DEFAULT_CACHE_SECTORS):
        self.height_fade_start, self.height_fade_end = height_fade_start, height_fade_end
        self.confidence_scale, self.neutral = confidence_scale, neutral
        self.cache_sectors = cache_sectors


class Sample:
    def __init__(self, basis, normalized, weight, confidence, sky_basis=None, sky=None):
        self.basis, self.normalized, self.weight, self.confidence = (
            basis, normalized, weight, confidence)
        # The sky sets (SKYS) weighted like `basis`, per direction and for the normal; zero
        # without them (mbake.h Sample::skyBasis, ::sky).
        self.sky_basis = sky_basis or [(0.0, 0.0, 0.0)] * 4
        self.sky = sky or (0.0, 0.0, 0.0)

    def irradiance(self, light):
        return denormalize(self.normalized, light)


def _mix(a, b, t):
    return f32(f32(a * f32(1.0 - t)) + f32(b * t))


class Sampler:
    """Evaluates the bake as the renderer's probe GI does without the camera fade; keeps the
    `cache_sectors` most recently used sectors decoded."""

    def __init__(self, file, settings=None):
        self.file = file
        self.settings = settings or SampleSettings()
        if self.settings.cache_sectors < 1:
            _fail(file.name, "sampler cache of 0 sectors (at least 1 is needed)")
        self._cache = {}  # index -> SectorData, in use order (dicts keep insertion order)

    def cached_sectors(self):
        return len(self._cache)

    def _sector(self, index):
        if index in self._cache:
            s = self._cache.pop(index)
        else:
            s = self.file.read_sector(index)
            if len(self._cache) >= self.settings.cache_sectors:
                del self._cache[next(iter(self._cache))]  # the least recently used
        self._cache[index] = s
        return s

    def _column(self, gx, gy, z):
        """The sector of column (gx, gy) and the record of its layer that a point at height z
        takes (probe_gi.h probeLayerCovers, as the renderer picks it); (None, None) where there
        is no probe."""
        h = self.file.header
        n = h.settings.sector_probes
        if gx < 0 or gy < 0:
            return None, None
        si, sj = gx // n, gy // n
        if si >= h.grid.sectors_x or sj >= h.grid.sectors_y:
            return None, None
        index = h.find_sector(si, sj)
        if index < 0:
            return None, None
        sec = self._sector(index)
        p = (gy - sj * n) * n + (gx - si * n)
        chosen = (None, None)
        ph = h.settings.probe_height
        for layer in [sec] + sec.layers:
            rec = layer.probes[p]
            if rec.state == PROBE_EMPTY:
                continue
            chosen = (layer, rec)
            if f32(rec.z - ph) <= f32(z + f32(PROBE_LAYER_TOLERANCE)):
                break
        return chosen

    def sample(self, position, hour, normal):
        h = self.file.header
        st = self.settings
        n = h.settings.sector_probes
        p = tuple(f32(c) for c in position)
        lo, hi, t = time_blend(h.settings.times, hour)
        sp = h.settings.spacing
        gxf = f32(f32(f32(p[0] - h.grid.origin_x) / sp) - 0.5)
        gyf = f32(f32(f32(p[1] - h.grid.origin_y) / sp) - 0.5)
        gx0, gy0 = math.floor(gxf), math.floor(gyf)
        fx, fy = f32(gxf - gx0), f32(gyf - gy0)
        sums = [[0.0] * 4 for _ in range(3)]
        sky_sums = [[0.0] * 4 for _ in range(3)]
        sum_w = 0.0
        sky_w = 0.0  # the weight of the probes with a sky set (height layers have none)
        fade_start, fade_end = f32(st.height_fade_start), f32(st.height_fade_end)
        ph = h.settings.probe_height
        for k in range(4):
            gx, gy = gx0 + (k & 1), gy0 + (k >> 1)
            sec, rec = self._column(gx, gy, p[2])
            if sec is None:
                continue
            wx = fx if k in (1, 3) else f32(1.0 - fx)
            wy = fy if k >= 2 else f32(1.0 - fy)
            dz = abs(f32(p[2] - f32(rec.z - ph)))
            ls = min(max(f32(f32(dz - fade_start) / max(f32(fade_end - fade_start), f32(1e-6))),
                         0.0), 1.0)
            w = f32(f32(wx * wy) * f32(1.0 - ls))
            if w <= 0.0:
                continue
            u, v = gx % n, gy % n
            scale = sec.scales[v * n + u]
            for c in range(3):
                a = sector_texel_offset(n, u, v, c, lo)
                b = sector_texel_offset(n, u, v, c, hi)
                for i in range(4):
                    value = _mix(decode_irradiance(sec.texture[a + i], scale),
                                 decode_irradiance(sec.texture[b + i], scale), t)
                    sums[c][i] = f32(sums[c][i] + f32(value * w))
                    if sec.has_sky():
                        sky = decode_irradiance(sec.sky_texture[sector_texel_offset(n, u, v, c, 0) + i],
                                                sec.sky_scales[v * n + u])
                        sky_sums[c][i] = f32(sky_sums[c][i] + f32(sky * w))
            sum_w = f32(sum_w + w)
            if sec.has_sky():
                sky_w = f32(sky_w + w)
        inv = f32(1.0 / sum_w) if sum_w > f32(1e-6) else 0.0
        sky_inv = f32(1.0 / sky_w) if sky_w > f32(1e-6) else 0.0
        basis = [tuple(f32(sums[c][i] * inv) for c in range(3)) for i in range(4)]
        normal = _unit(normal)
        e = reconstruct(normal, basis, h.settings.basis)
        conf = min(max(f32(sum_w * f32(st.confidence_scale)), 0.0), 1.0)
        neutral = tuple(f32(x) for x in st.neutral)
        normalized = tuple(_mix(neutral[c], e[c], conf) for c in range(3))
        sky_basis = [tuple(f32(sky_sums[c][i] * sky_inv) for c in range(3)) for i in range(4)]
        return Sample(basis, normalized, sum_w, conf, sky_basis,
                      reconstruct(normal, sky_basis, h.settings.basis))
