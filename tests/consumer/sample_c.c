/* What an engine in C does with the C API (include/meridian/mbake_c.h, library Meridian::mbake_c),
 * compiled as C99:
 *   mbake_sample_c FILE X Y Z HOUR NX NY NZ R G B
 * X, Y, Z is a probe's position and R G B its irradiance for the normal at the hour, as
 * `meridian probe --json` prints them; the sample is taken at that column's ground (Z - the bake's
 * probe height), where only that probe has weight. Checks, exiting 3 at the first that fails:
 * the info and sector listing agree with the probe (its sector is listed, its record is baked or
 * replaced at height Z), the sample equals R G B within 1e-5 with weight 1, de-normalization
 * multiplies by the light, and errors name their input: a missing file, a truncated copy in memory,
 * a copy with one sector byte flipped (found when sampling, not when opening). */
#include <meridian/mbake_c.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int failures = 0;

static void check(int ok, const char* what) {
    if (!ok) {
        fprintf(stderr, "FAILED: %s\n", what);
        ++failures;
    }
}

static int startsWith(const char* s, const char* prefix) {
    return strncmp(s, prefix, strlen(prefix)) == 0;
}

static unsigned char* readAll(const char* path, size_t* size) {
    FILE* f = fopen(path, "rb");
    unsigned char* bytes;
    long n;
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    bytes = (unsigned char*)malloc((size_t)n);
    if (bytes && fread(bytes, 1, (size_t)n, f) != (size_t)n) {
        free(bytes);
        bytes = NULL;
    }
    fclose(f);
    *size = (size_t)n;
    return bytes;
}

/* The errors: each message starts with the name of what was opened. */
static void checkErrors(const char* path, const float p[3], float hour, const float n[3]) {
    char err[512], missing[600];
    size_t size = 0, sectorOffset;
    unsigned char* bytes = readAll(path, &size);
    mbake_file* f;
    mbake_sector sec;
    mbake_sample_result s;
    snprintf(missing, sizeof missing, "%s.missing", path);
    check(mbake_open(missing, err, sizeof err) == NULL, "a missing file does not open");
    check(startsWith(err, missing) && strstr(err, "cannot open") != NULL,
          "the missing file's message names it");
    printf("missing file: %s\n", err);
    check(bytes != NULL && size > 200, "the bake reads into memory");
    if (!bytes) return;
    check(mbake_open_memory(bytes, 100, "truncated-copy", err, sizeof err) == NULL,
          "a truncated copy does not open");
    check(startsWith(err, "truncated-copy: ") && strstr(err, "truncated") != NULL,
          "the truncated copy's message names it");
    printf("truncated copy: %s\n", err);

    f = mbake_open(path, err, sizeof err);
    check(f != NULL && mbake_sector_at(f, 0, &sec) == MBAKE_OK, "sector 0 is listed");
    sectorOffset = f ? (size_t)sec.offset : 0;
    mbake_close(f);
    bytes[sectorOffset + 5] ^= 0x40; /* a texel byte of sector 0 */
    f = mbake_open_memory(bytes, size, "flipped-copy", err, sizeof err);
    check(f != NULL, "a copy with a flipped sector byte opens (sectors are read on demand)");
    if (f) {
        /* Sample every sector until the corrupt one is read. */
        int rc = MBAKE_OK;
        mbake_file_info info;
        uint32_t k;
        mbake_info(f, &info);
        for (k = 0; k < info.sector_count && rc == MBAKE_OK; ++k) {
            float q[3];
            mbake_sector_at(f, k, &sec);
            q[0] = info.grid_origin[0] + ((float)sec.i + 0.5f) * info.sector_size;
            q[1] = info.grid_origin[1] + ((float)sec.j + 0.5f) * info.sector_size;
            q[2] = p[2];
            rc = mbake_sample(f, q, hour, n, &s);
        }
        check(rc == MBAKE_ERROR_FILE, "sampling the flipped sector fails");
        check(startsWith(mbake_error(f), "flipped-copy: ") &&
                  strstr(mbake_error(f), "CRC-32") != NULL,
              "the flipped copy's message names it and the CRC");
        printf("flipped copy: %s\n", mbake_error(f));
        check(mbake_sample(f, p, hour, n, NULL) == MBAKE_ERROR_ARGUMENT,
              "a NULL output is an argument error");
        mbake_close(f);
    }
    free(bytes);
}

int main(int argc, char** argv) {
    char err[512];
    float p[3], n[3], expected[3], light[3] = {2.0f, 1.0f, 0.5f}, e[3];
    float hour;
    int c, index, gx, gy;
    mbake_file* f;
    mbake_file_info info;
    mbake_sample_result s;
    mbake_probe* probes;
    if (argc != 12) {
        fprintf(stderr, "usage: mbake_sample_c FILE X Y Z HOUR NX NY NZ R G B\n");
        return 2;
    }
    for (c = 0; c < 3; ++c) {
        p[c] = strtof(argv[2 + c], NULL);
        n[c] = strtof(argv[6 + c], NULL);
        expected[c] = strtof(argv[9 + c], NULL);
    }
    hour = strtof(argv[5], NULL);
    f = mbake_open(argv[1], err, sizeof err);
    if (!f) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    check(mbake_info(f, &info) == MBAKE_OK, "mbake_info");
    check(info.version == 2 && info.time_count >= 1 && info.sector_count >= 1,
          "version 2 with times and sectors");
    check(strcmp(info.world_kind, "town") == 0, "a town bake");
    /* The probe's column, its sector in the listing, its record. */
    gx = (int)floorf((p[0] - info.grid_origin[0]) / info.spacing);
    gy = (int)floorf((p[1] - info.grid_origin[1]) / info.spacing);
    index = mbake_find_sector(f, gx / (int)info.sector_probes, gy / (int)info.sector_probes);
    check(index >= 0, "the probe's sector is stored");
    probes = (mbake_probe*)malloc(sizeof(mbake_probe) * info.sector_probes * info.sector_probes);
    if (index >= 0 && probes) {
        const int u = gx % (int)info.sector_probes, v = gy % (int)info.sector_probes;
        const mbake_probe* r = &probes[v * (int)info.sector_probes + u];
        check(mbake_read_sector(f, (uint32_t)index, NULL, 0, probes,
                                (size_t)info.sector_probes * info.sector_probes) == MBAKE_OK,
              "mbake_read_sector");
        check(r->state != MBAKE_PROBE_EMPTY && fabsf(r->z - p[2]) <= 1e-4f,
              "the record is the probe's");
        check(r->scale > 0.0f && r->scale <= 2.0f, "a stored probe has its encoding scale");
    }
    free(probes);
    p[2] -= info.probe_height; /* its ground */
    check(mbake_sample(f, p, hour, n, &s) == MBAKE_OK, "mbake_sample");
    printf("%.9g %.9g %.9g (weight %.6f)\n", s.normalized[0], s.normalized[1], s.normalized[2],
           s.weight);
    check(fabsf(s.weight - 1.0f) <= 1e-5f, "only the probe has weight");
    for (c = 0; c < 3; ++c) check(fabsf(s.normalized[c] - expected[c]) <= 1e-5f, "the sample");
    mbake_denormalize(s.normalized, light, e);
    for (c = 0; c < 3; ++c) check(e[c] == s.normalized[c] * light[c], "de-normalization");
    mbake_close(f);
    checkErrors(argv[1], p, hour, n);
    return failures ? 3 : 0;
}
