// The C API (include/meridian/mbake_c.h) over the C++ reader (include/meridian/mbake.h): every
// function converts arguments, calls mbake.h and turns its exceptions into a status code and the
// handle's message. No reading, validation or evaluation logic of its own.
#include "meridian/mbake_c.h"

#include "meridian/mbake.h"

#include <algorithm>
#include <cstring>
#include <memory>
#include <new>
#include <optional>
#include <string>

namespace mb = meridian::mbake;

struct mbake_file {
    std::unique_ptr<mb::File> file;
    std::optional<mb::Sampler> sampler; // made on first use, remade by mbake_set_sample_settings
    mb::SampleSettings settings;
    std::string error;
};

namespace {

void copyMessage(const std::string& message, char* out, size_t size) {
    if (!out || size == 0) return;
    const size_t n = std::min(message.size(), size - 1);
    std::memcpy(out, message.data(), n);
    out[n] = '\0';
}

// Runs f on the handle: MBAKE_OK, or the code and message of what went wrong.
template <typename F>
int guarded(mbake_file* file, F&& f) {
    if (!file) return MBAKE_ERROR_ARGUMENT;
    file->error.clear();
    try {
        return f();
    } catch (const mb::Error& e) {
        file->error = e.what();
        return MBAKE_ERROR_FILE;
    } catch (const std::bad_alloc&) {
        file->error = file->file->name() + ": out of memory";
        return MBAKE_ERROR_FILE;
    } catch (const std::exception& e) {
        file->error = file->file->name() + ": " + e.what();
        return MBAKE_ERROR_FILE;
    }
}

int argumentError(mbake_file* file, const std::string& what) {
    file->error = file->file->name() + ": " + what;
    return MBAKE_ERROR_ARGUMENT;
}

template <typename Make>
mbake_file* openWith(Make&& make, const std::string& name, char* error, size_t errorSize) {
    try {
        auto handle = std::make_unique<mbake_file>();
        handle->file = std::make_unique<mb::File>(make());
        copyMessage("", error, errorSize);
        return handle.release();
    } catch (const mb::Error& e) {
        copyMessage(e.what(), error, errorSize);
    } catch (const std::exception& e) {
        copyMessage(name + ": " + e.what(), error, errorSize);
    }
    return nullptr;
}

mb::Sampler& sampler(mbake_file* f) {
    if (!f->sampler) f->sampler.emplace(*f->file, f->settings);
    return *f->sampler;
}

} // namespace

extern "C" {

mbake_file* mbake_open(const char* path, char* error, size_t errorSize) {
    if (!path) {
        copyMessage("mbake_open: no path given", error, errorSize);
        return nullptr;
    }
    return openWith([&] { return mb::File::open(path); }, path, error, errorSize);
}

mbake_file* mbake_open_memory(const void* data, size_t size, const char* name, char* error,
                              size_t errorSize) {
    const std::string nm = name ? name : "(memory)";
    if (!data && size > 0) {
        copyMessage(nm + ": no bytes given", error, errorSize);
        return nullptr;
    }
    static const uint8_t none = 0;
    return openWith([&] { return mb::File::openMemory(data ? data : &none, size, nm); }, nm, error,
                    errorSize);
}

void mbake_close(mbake_file* file) {
    delete file;
}

const char* mbake_error(const mbake_file* file) {
    return file ? file->error.c_str() : "mbake: no file (NULL handle)";
}

int mbake_info(mbake_file* file, mbake_file_info* out) {
    return guarded(file, [&] {
        if (!out) return argumentError(file, "mbake_info: no output");
        const mb::Header& h = file->file->header();
        const mb::Settings& s = h.settings;
        mbake_file_info i{};
        i.version = h.version;
        i.file_bytes = h.fileBytes;
        i.content_hash = h.world.contentHash;
        i.world_kind = h.world.kind.c_str();
        i.world_path = h.world.path.c_str();
        i.town_seed = h.world.seed;
        i.town_size = h.world.size;
        i.latitude_deg = h.location.latitudeDeg;
        i.longitude_deg = h.location.longitudeDeg;
        i.timezone_hours = h.location.timezoneHours;
        i.year = h.location.year;
        i.month = h.location.month;
        i.day = h.location.day;
        i.placement = uint32_t(s.placement);
        i.spacing = s.spacing;
        i.sector_probes = s.sectorProbes;
        i.probe_height = s.probeHeight;
        i.face_resolution = s.faceResolution;
        i.capture_distance = s.captureDistance;
        i.shadow_texel = s.shadowTexel;
        i.ambient = s.ambient;
        i.irradiance_max = s.irradianceMax;
        i.encoding_curve = s.encodingCurve;
        i.bounces = s.bounces;
        i.basis = s.basis;
        i.grid_origin[0] = h.grid.originX;
        i.grid_origin[1] = h.grid.originY;
        i.sectors_x = h.grid.sectorsX;
        i.sectors_y = h.grid.sectorsY;
        i.sector_size = h.sectorSize();
        i.time_count = h.timeCount(); // <= MBAKE_MAX_TIMES: mbake.h validates it
        std::copy(s.times.begin(), s.times.end(), i.times);
        i.sector_count = uint32_t(h.sectors.size());
        i.sector_texture_bytes = uint32_t(h.sectorTextureBytes());
        i.has_sky = h.hasSky() ? 1u : 0u;
        i.sky_texture_bytes = h.hasSky() ? uint32_t(h.skyTextureBytes()) : 0u;
        i.layers = s.layers;
        *out = i;
        return MBAKE_OK;
    });
}

int mbake_time_light(mbake_file* file, uint32_t time, mbake_light* out) {
    return guarded(file, [&] {
        const mb::Header& h = file->file->header();
        if (!out) return argumentError(file, "mbake_time_light: no output");
        if (time >= h.lights.size())
            return argumentError(file, "baked time " + std::to_string(time) + " does not exist (" +
                                           std::to_string(h.lights.size()) + " times)");
        const mb::TimeLight& l = h.lights[time];
        out->hour = l.hour;
        std::copy(l.direction, l.direction + 3, out->direction);
        out->kind = uint32_t(l.kind);
        out->intensity_scale = l.intensityScale;
        out->sun_weight = l.sunWeight;
        return MBAKE_OK;
    });
}

int mbake_sector_at(mbake_file* file, uint32_t index, mbake_sector* out) {
    return guarded(file, [&] {
        const mb::Header& h = file->file->header();
        if (!out) return argumentError(file, "mbake_sector_at: no output");
        if (index >= h.sectors.size())
            return argumentError(file, "sector " + std::to_string(index) + " does not exist (" +
                                           std::to_string(h.sectors.size()) + " sectors)");
        const mb::SectorEntry& e = h.sectors[index];
        *out = mbake_sector{e.i, e.j, e.offset, e.bytes, e.crc};
        return MBAKE_OK;
    });
}

int32_t mbake_find_sector(mbake_file* file, int32_t i, int32_t j) {
    if (!file) return -1;
    file->error.clear();
    return file->file->header().findSector(i, j);
}

int mbake_read_sector(mbake_file* file, uint32_t index, uint8_t* texture, size_t textureBytes,
                      mbake_probe* probes, size_t probeCount) {
    return mbake_read_sector_layer(file, index, 0, texture, textureBytes, probes, probeCount);
}

int32_t mbake_sector_layers(mbake_file* file, uint32_t index) {
    if (!file) return -1;
    file->error.clear();
    const mb::Header& h = file->file->header();
    if (index >= h.sectors.size()) {
        argumentError(file, "sector " + std::to_string(index) + " does not exist (" +
                                std::to_string(h.sectors.size()) + " sectors)");
        return -1;
    }
    const int k = h.findLayers(h.sectors[index].i, h.sectors[index].j);
    return k < 0 ? 0 : int32_t(h.layerSectors[size_t(k)].layers);
}

int mbake_read_sector_layer(mbake_file* file, uint32_t index, uint32_t layer, uint8_t* texture,
                            size_t textureBytes, mbake_probe* probes, size_t probeCount) {
    return guarded(file, [&] {
        const mb::Header& h = file->file->header();
        const size_t n = h.settings.sectorProbes;
        if (texture && textureBytes != h.sectorTextureBytes())
            return argumentError(file, "mbake_read_sector: texture buffer of " +
                                           std::to_string(textureBytes) + " bytes, " +
                                           std::to_string(h.sectorTextureBytes()) + " needed");
        if (probes && probeCount != n * n)
            return argumentError(file, "mbake_read_sector: " + std::to_string(probeCount) +
                                           " probe records, " + std::to_string(n * n) + " needed");
        const mb::SectorData all = file->file->readSector(index); // throws for a bad index too
        if (layer > all.layers.size())
            return argumentError(file, "sector " + std::to_string(index) + " has no layer " +
                                           std::to_string(layer) + " (" +
                                           std::to_string(all.layers.size()) + " extra layers)");
        const mb::SectorData& d = layer == 0 ? all : all.layers[layer - 1];
        if (texture) std::memcpy(texture, d.texture.data(), d.texture.size());
        if (probes)
            for (size_t p = 0; p < d.probes.size(); ++p)
                probes[p] = mbake_probe{d.probes[p].z, uint8_t(d.probes[p].state),
                                        d.probes[p].linkDx, d.probes[p].linkDy, d.scales[p]};
        return MBAKE_OK;
    });
}

int mbake_read_sector_sky(mbake_file* file, uint32_t index, uint8_t* skyTexture,
                          size_t skyTextureBytes, float* skyScales, size_t scaleCount) {
    return guarded(file, [&] {
        const mb::Header& h = file->file->header();
        const size_t n = h.settings.sectorProbes;
        if (!h.hasSky())
            return argumentError(file, "mbake_read_sector_sky: the file has no sky sets (SKYS)");
        if (skyTexture && skyTextureBytes != h.skyTextureBytes())
            return argumentError(file, "mbake_read_sector_sky: texture buffer of " +
                                           std::to_string(skyTextureBytes) + " bytes, " +
                                           std::to_string(h.skyTextureBytes()) + " needed");
        if (skyScales && scaleCount != n * n)
            return argumentError(file, "mbake_read_sector_sky: " + std::to_string(scaleCount) +
                                           " sky scales, " + std::to_string(n * n) + " needed");
        const mb::SectorData d = file->file->readSector(index); // throws for a bad index too
        if (skyTexture) std::memcpy(skyTexture, d.skyTexture.data(), d.skyTexture.size());
        if (skyScales) std::copy(d.skyScales.begin(), d.skyScales.end(), skyScales);
        return MBAKE_OK;
    });
}

void mbake_default_sample_settings(mbake_sample_settings* out) {
    if (!out) return;
    const mb::SampleSettings d;
    out->height_fade_start = d.heightFadeStart;
    out->height_fade_end = d.heightFadeEnd;
    out->confidence_scale = d.confidenceScale;
    std::copy(d.neutral, d.neutral + 3, out->neutral);
    out->cache_sectors = d.cacheSectors;
}

int mbake_set_sample_settings(mbake_file* file, const mbake_sample_settings* settings) {
    return guarded(file, [&] {
        if (!settings) return argumentError(file, "mbake_set_sample_settings: no settings");
        mb::SampleSettings s;
        s.heightFadeStart = settings->height_fade_start;
        s.heightFadeEnd = settings->height_fade_end;
        s.confidenceScale = settings->confidence_scale;
        std::copy(settings->neutral, settings->neutral + 3, s.neutral);
        s.cacheSectors = settings->cache_sectors;
        file->sampler.reset();
        file->sampler.emplace(*file->file, s); // throws (naming the file) for 0 cache sectors
        file->settings = s;
        return MBAKE_OK;
    });
}

int mbake_sample(mbake_file* file, const float position[3], float hour, const float normal[3],
                 mbake_sample_result* out) {
    return guarded(file, [&] {
        if (!position || !normal || !out)
            return argumentError(file, "mbake_sample: position, normal and output are needed");
        const mb::Sample s = sampler(file).sample(position, hour, normal);
        std::copy(s.normalized, s.normalized + 3, out->normalized);
        for (int b = 0; b < 4; ++b) std::copy(s.basis[b], s.basis[b] + 3, out->basis[b]);
        out->weight = s.weight;
        out->confidence = s.confidence;
        std::copy(s.sky, s.sky + 3, out->sky);
        for (int b = 0; b < 4; ++b) std::copy(s.skyBasis[b], s.skyBasis[b] + 3, out->sky_basis[b]);
        return MBAKE_OK;
    });
}

void mbake_denormalize(const float normalized[3], const float light[3], float out[3]) {
    if (!normalized || !light || !out) return;
    mb::Sample s;
    std::copy(normalized, normalized + 3, s.normalized);
    s.irradiance(light, out);
}

} // extern "C"
