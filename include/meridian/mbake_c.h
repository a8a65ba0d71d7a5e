/* mbake_c.h — the C API of Meridian's bake reader, for engines written in C or in languages that
 * call C (C#, Rust, Python ctypes, ...).
 *
 * C99. Every function is a thin wrapper over include/meridian/mbake.h (the one reader of the
 * format: the same validation, CRC checks, interpolation and error messages); the library
 * Meridian::mbake_c (libmeridian_mbake_c, src/mbake_c/mbake_c.cpp) compiles it. docs/bake-format.md
 * documents the file and the evaluation; docs/engine-integration.md this API.
 *
 * Use:
 *   char err[512];
 *   mbake_file* f = mbake_open("town.mbake", err, sizeof err);
 *   if (!f) { fprintf(stderr, "%s\n", err); return 1; }     // "town.mbake: what is wrong"
 *   mbake_file_info info;  mbake_info(f, &info);
 *   const float p[3] = {x, y, z}, n[3] = {0, 0, 1};
 *   mbake_sample_result s;
 *   if (mbake_sample(f, p, 17.5f, n, &s) != MBAKE_OK) fprintf(stderr, "%s\n", mbake_error(f));
 *   float e[3];  mbake_denormalize(s.normalized, light_rgb, e);
 *   mbake_close(f);
 *
 * Errors: a function that can fail returns MBAKE_OK (0) or an MBAKE_ERROR_* code; the message,
 * "NAME: what is wrong" with NAME the path (or the name given to mbake_open_memory), is then
 * mbake_error(f) until the next call on that handle. No function throws or aborts.
 * Threads: a handle is used by one thread at a time (sampling updates its sector cache); open one
 * handle per thread, or lock around calls. Different handles are independent.
 */
#ifndef MERIDIAN_MBAKE_C_H
#define MERIDIAN_MBAKE_C_H

#include <stddef.h>
#include <stdint.h>

#if defined(_WIN32) && defined(MERIDIAN_MBAKE_C_BUILD)
#define MBAKE_API __declspec(dllexport)
#elif defined(_WIN32)
#define MBAKE_API __declspec(dllimport)
#elif defined(__GNUC__)
#define MBAKE_API __attribute__((visibility("default")))
#else
#define MBAKE_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* Status codes. */
#define MBAKE_OK 0
#define MBAKE_ERROR_FILE 1     /* the file is unreadable or invalid (message names it) */
#define MBAKE_ERROR_ARGUMENT 2 /* a null pointer, an index out of range, a buffer too small */

#define MBAKE_MAX_TIMES 24 /* baked times per file (docs/bake-format.md, "Reader limits") */

/* Placement (INFO placement). */
#define MBAKE_PLACEMENT_NAVMESH 0
#define MBAKE_PLACEMENT_GRID 1
/* What the 4 values per probe are (INFO basis, docs/probe-basis.md); mbake_sample reconstructs
   with the file's. */
#define MBAKE_BASIS_SEED 0
#define MBAKE_BASIS_SH1 1
/* Kind of a baked time's main light (LITE kind). */
#define MBAKE_LIGHT_SUN 0
#define MBAKE_LIGHT_MOON 1
#define MBAKE_LIGHT_STAND_IN 2
#define MBAKE_LIGHT_OTHER 3
/* Probe state (SDAT probe record). */
#define MBAKE_PROBE_EMPTY 0
#define MBAKE_PROBE_BAKED 1
#define MBAKE_PROBE_REPLACED 2

typedef struct mbake_file mbake_file; /* opaque */

/* The INFO section and sizes derived from it (docs/bake-format.md, "INFO"). */
typedef struct mbake_file_info {
    uint32_t version;
    uint64_t file_bytes;
    uint64_t content_hash;
    const char* world_kind; /* "town" or "gltf"; valid until mbake_close */
    const char* world_path; /* the glTF file as given to `bake`, "" for a town */
    uint32_t town_seed;
    float town_size;
    double latitude_deg, longitude_deg, timezone_hours;
    int32_t year, month, day;
    uint32_t placement;     /* MBAKE_PLACEMENT_* */
    float spacing;          /* metres between probe columns */
    uint32_t sector_probes; /* N: a sector is N x N columns */
    float probe_height;
    uint32_t face_resolution;
    float capture_distance, shadow_texel, ambient, irradiance_max;
    /* basis: MBAKE_BASIS_* */
    uint32_t encoding_curve, bounces, basis;
    float grid_origin[2]; /* world XY of the grid's south-west corner */
    uint32_t sectors_x, sectors_y;
    float sector_size; /* spacing * N, metres */
    uint32_t time_count;
    float times[MBAKE_MAX_TIMES];  /* baked hours, time_count of them */
    uint32_t sector_count;         /* stored sectors */
    uint32_t sector_texture_bytes; /* 3N * T N * 4: one sector's RGBA8 texture */
    uint32_t has_sky;              /* 1 when the file holds the probes' sky sets (SKYS) */
    uint32_t sky_texture_bytes;    /* 3N * N * 4: one sector's RGBA8 sky texels (0 without SKYS) */
    uint32_t layers; /* K: height layers, probes per column at most (LAYR; 1 without) */
} mbake_file_info;

/* The main light of one baked time (LITE). */
typedef struct mbake_light {
    float hour;
    float direction[3]; /* unit, towards the light (+X east, +Y north, +Z up) */
    uint32_t kind;      /* MBAKE_LIGHT_* */
    float intensity_scale;
    float sun_weight;
} mbake_light;

/* One entry of the sector table (STAB). */
typedef struct mbake_sector {
    int32_t i, j;    /* sector column and row */
    uint64_t offset; /* of its block in the file */
    uint32_t bytes, crc;
} mbake_sector;

/* One probe record of a sector (SDAT). */
typedef struct mbake_probe {
    float z;       /* world height, 0 when empty */
    uint8_t state; /* MBAKE_PROBE_* */
    int8_t link_dx, link_dy;
    float
        scale; /* encoding scale M (PSCL): a texel byte q decodes to M (q / 255)^3; 0 when empty */
} mbake_probe;

/* Interpolation settings (mbake::SampleSettings; the renderer's defaults). */
typedef struct mbake_sample_settings {
    float height_fade_start, height_fade_end; /* metres: 3, 8 */
    float confidence_scale;                   /* 2 */
    float neutral[3];                         /* 0.06 each */
    uint32_t cache_sectors; /* decoded sectors kept, least recently used out: 16 */
} mbake_sample_settings;

typedef struct mbake_sample_result {
    float normalized[3]; /* normalized irradiance for the normal, faded to neutral by confidence */
    float basis[4][3];   /* the weighted, time-blended basis irradiances (before the fade) */
    float weight;        /* sum of the probe weights */
    float confidence;    /* saturate(weight * confidence_scale) */
    /* The sky sets (SKYS; zero without them), weighted like basis[]: irradiance from a sky of
     * unit radiance divided by pi, for the normal and per basis direction, before any fade
     * (docs/bake-format.md, "SKYS"). */
    float sky[3];
    float sky_basis[4][3];
} mbake_sample_result;

/* Opens and validates a bake (header, tables, their CRCs). NULL on failure, with the message in
 * error (if not NULL; truncated to error_size, always NUL-terminated). */
MBAKE_API mbake_file* mbake_open(const char* path, char* error, size_t error_size);
/* Likewise over bytes in memory, which must stay valid until mbake_close; name names them in
 * messages. */
MBAKE_API mbake_file* mbake_open_memory(const void* data, size_t size, const char* name,
                                        char* error, size_t error_size);
MBAKE_API void mbake_close(mbake_file* file); /* NULL is allowed */

/* The message of the last failed call on this handle, "" after a call that succeeded. */
MBAKE_API const char* mbake_error(const mbake_file* file);

MBAKE_API int mbake_info(mbake_file* file, mbake_file_info* out);
/* The main light of baked time `time` (0 .. time_count - 1). */
MBAKE_API int mbake_time_light(mbake_file* file, uint32_t time, mbake_light* out);

/* Sector listing: entry `index` (0 .. sector_count - 1) of the table, sorted by (j, i). */
MBAKE_API int mbake_sector_at(mbake_file* file, uint32_t index, mbake_sector* out);
/* The table index of sector (i, j), or -1 when it is not stored (no probes there). */
MBAKE_API int32_t mbake_find_sector(mbake_file* file, int32_t i, int32_t j);
/* Reads sector `index`, CRC-checked and validated: its texture (sector_texture_bytes bytes, the
 * layout of docs/bake-format.md "SDAT", uploadable as R8G8B8A8_UNORM) and N * N probe records
 * (probes[v * N + u]). Either buffer may be NULL; a non-NULL one must have the size given. */
MBAKE_API int mbake_read_sector(mbake_file* file, uint32_t index, uint8_t* texture,
                                size_t texture_bytes, mbake_probe* probes, size_t probe_count);
/* Height layers (docs/bake-format.md, "LAYR"): the extra layers sector `index` stores (0 .. K - 1;
 * -1 on failure), and layer `layer` of it (0 is mbake_read_sector's; 1 .. that count the extra
 * ones, laid out as layer 0), with the buffers as mbake_read_sector's. */
MBAKE_API int32_t mbake_sector_layers(mbake_file* file, uint32_t index);
MBAKE_API int mbake_read_sector_layer(mbake_file* file, uint32_t index, uint32_t layer,
                                      uint8_t* texture, size_t texture_bytes, mbake_probe* probes,
                                      size_t probe_count);

/* Reads sector `index`'s sky set (SKYS), CRC-checked: sky_texture_bytes bytes of RGBA8 texels
 * (x = u * 3 + channel, y = v; texel RGBA = basis directions 0..3) and N * N sky scales
 * (sky_scales[v * N + u]: a byte q decodes to scale (q / 255)^3). Either buffer may be NULL.
 * Fails when the file has no sky sets (has_sky 0). */
MBAKE_API int mbake_read_sector_sky(mbake_file* file, uint32_t index, uint8_t* sky_texture,
                                    size_t sky_texture_bytes, float* sky_scales,
                                    size_t scale_count);

MBAKE_API void mbake_default_sample_settings(mbake_sample_settings* out);
/* Replaces the interpolation settings (and empties the sector cache). */
MBAKE_API int mbake_set_sample_settings(mbake_file* file, const mbake_sample_settings* settings);
/* Evaluates the bake at world position p, hour (any value, wrapped to [0, 24)) and unit normal n
 * as the renderer's probe GI does without its camera fade (docs/bake-format.md,
 * "Evaluating a probe"). Fails when a sector it needs is corrupt. */
MBAKE_API int mbake_sample(mbake_file* file, const float position[3], float hour,
                           const float normal[3], mbake_sample_result* out);
/* De-normalization: irradiance = normalized * light, light the main light's irradiance (RGB colour
 * x intensity; the renderer's: weather colour x intensity x intensity_scale). */
MBAKE_API void mbake_denormalize(const float normalized[3], const float light[3], float out[3]);

#ifdef __cplusplus
}
#endif

#endif /* MERIDIAN_MBAKE_C_H */
