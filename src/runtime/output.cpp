#include "runtime/output.h"

#include "core/colour.h"
#include "core/file.h"
#include "shaders/shared/tonemap.h"

#include <cmath>

namespace meridian::runtime {

Image8 toneMappedView(const ImageF& layer, float exposure) {
    Image8 out = makeImage8(layer.width, layer.height);
    for (size_t i = 0; i < size_t(layer.width) * layer.height; ++i) {
        const float* p = &layer.rgba[i * 4];
        vec3 c = shared::toneMap(vec3(p[0], p[1], p[2]), exposure);
        out.rgba[i * 4 + 0] = linearToSrgb8(c.x);
        out.rgba[i * 4 + 1] = linearToSrgb8(c.y);
        out.rgba[i * 4 + 2] = linearToSrgb8(c.z);
        out.rgba[i * 4 + 3] = 255;
    }
    return out;
}

namespace {

// Data layers are shown as values: normals as n * 0.5 + 0.5 (no sRGB curve), distance as grey
// scaled to the farthest pixel, albedo through the sRGB curve.
Image8 normalView(const ImageF& normal) {
    Image8 out = makeImage8(normal.width, normal.height);
    for (size_t i = 0; i < size_t(normal.width) * normal.height; ++i)
        for (int c = 0; c < 3; ++c)
            out.rgba[i * 4 + size_t(c)] = uint8_t(std::lround(
                std::clamp(normal.rgba[i * 4 + size_t(c)] * 0.5f + 0.5f, 0.0f, 1.0f) * 255.0f));
    return out;
}

Image8 distanceView(const ImageF& distance) {
    float far = 1e-3f;
    for (size_t i = 0; i < distance.rgba.size(); i += 4) far = std::max(far, distance.rgba[i]);
    Image8 out = makeImage8(distance.width, distance.height);
    for (size_t i = 0; i < size_t(distance.width) * distance.height; ++i) {
        const float d = distance.rgba[i * 4];
        const uint8_t v = d > 0.0f ? uint8_t(std::lround(255.0f * (1.0f - d / far))) : 0;
        out.rgba[i * 4] = out.rgba[i * 4 + 1] = out.rgba[i * 4 + 2] = v;
    }
    return out;
}

// A value in [0, 1] (SSAO) as grey, linearly (no sRGB curve: 50 % occluded reads as 128).
Image8 valueView(const ImageF& value) {
    Image8 out = makeImage8(value.width, value.height);
    for (size_t i = 0; i < size_t(value.width) * value.height; ++i) {
        const uint8_t v = uint8_t(std::lround(std::clamp(value.rgba[i * 4], 0.0f, 1.0f) * 255.0f));
        out.rgba[i * 4] = out.rgba[i * 4 + 1] = out.rgba[i * 4 + 2] = v;
    }
    return out;
}

Image8 opaque(const ImageF& image) {
    ImageF copy = image;
    for (size_t i = 3; i < copy.rgba.size(); i += 4) copy.rgba[i] = 1.0f;
    return toSrgb8(copy);
}

// Box-filtered downscale by an integer factor (1 = copy).
Image8 downscale(const Image8& in, uint32_t factor) {
    if (factor <= 1) return in;
    Image8 out = makeImage8(std::max(1u, in.width / factor), std::max(1u, in.height / factor));
    for (uint32_t y = 0; y < out.height; ++y)
        for (uint32_t x = 0; x < out.width; ++x)
            for (int c = 0; c < 4; ++c) {
                uint32_t sum = 0, n = 0;
                for (uint32_t dy = 0; dy < factor; ++dy)
                    for (uint32_t dx = 0; dx < factor; ++dx) {
                        uint32_t sx = x * factor + dx, sy = y * factor + dy;
                        if (sx < in.width && sy < in.height) {
                            sum += in.pixel(sx, sy)[c];
                            ++n;
                        }
                    }
                out.pixel(x, y)[c] = uint8_t((sum + n / 2) / std::max(1u, n));
            }
    return out;
}

} // namespace

Image8 contactSheet(const FrameLayers& layers, float exposure, uint32_t tileWidth) {
    std::vector<std::pair<std::string, Image8>> tiles = {
        {"direct (sun/moon + shadow)", toneMappedView(layers.direct, exposure)},
        {"sky: probes + world AO", toneMappedView(layers.sky, exposure)},
        {"indirect (probe GI)", toneMappedView(layers.indirect, exposure)},
        {"combined", toneMappedView(layers.combined, exposure)},
        {"final (tone mapped)", opaque(layers.final)},
        {"ssao", valueView(layers.ssao)},
        {"combined x ssao", toneMappedView(layers.combinedSsao, exposure)},
        {"ssr (reflected x F)", toneMappedView(layers.ssr, exposure)},
        {"albedo", opaque(layers.albedo)},
        {"normal", normalView(layers.normal)},
        {"distance", distanceView(layers.distance)},
    };
    if (!layers.fogInscatter.rgba.empty() && !layers.fogTransmittance.rgba.empty()) {
        tiles.push_back({"fog in-scattering", toneMappedView(layers.fogInscatter, exposure)});
        tiles.push_back({"fog transmittance", opaque(layers.fogTransmittance)});
    }
    if (!layers.rain.rgba.empty()) tiles.push_back({"rain", toneMappedView(layers.rain, exposure)});
    const uint32_t w = layers.combined.width;
    const uint32_t factor = std::max(1u, (w + tileWidth - 1) / std::max(1u, tileWidth));
    const Image8 probe = downscale(tiles[0].second, factor);
    const uint32_t tw = probe.width, th = probe.height;
    const int labelH = 12, pad = 4, columns = 4;
    const int rows = int((tiles.size() + columns - 1) / columns);
    Image8 sheet = makeImage8(uint32_t(columns * (int(tw) + pad) + pad),
                              uint32_t(rows * (int(th) + labelH + pad) + pad), {24, 24, 24, 255});
    for (size_t i = 0; i < tiles.size(); ++i) {
        const Image8 t = downscale(tiles[i].second, factor);
        const int x0 = pad + int(i % columns) * (int(tw) + pad);
        const int y0 = pad + int(i / columns) * (int(th) + labelH + pad);
        drawText(sheet, x0, y0 + 2, tiles[i].first, {230, 230, 230, 255});
        for (uint32_t y = 0; y < t.height && y < th; ++y)
            for (uint32_t x = 0; x < t.width && x < tw; ++x) {
                uint8_t* d = sheet.pixel(uint32_t(x0) + x, uint32_t(y0 + labelH) + y);
                const uint8_t* s = t.pixel(x, y);
                d[0] = s[0];
                d[1] = s[1];
                d[2] = s[2];
                d[3] = 255;
            }
    }
    return sheet;
}

void writeLayers(const std::filesystem::path& dir, const FrameLayers& layers, float exposure) {
    std::filesystem::create_directories(dir);
    const std::pair<const char*, const ImageF*> lighting[] = {
        {"direct", &layers.direct},
        {"sky_worldao", &layers.sky},
        {"indirect", &layers.indirect},
        {"combined", &layers.combined},
        {"combined_ssao", &layers.combinedSsao},
        {"ssr", &layers.ssr}};
    for (const auto& [name, image] : lighting) {
        writePng(dir / (std::string(name) + ".png"), toneMappedView(*image, exposure));
        writeExr(dir / (std::string(name) + ".exr"), *image);
    }
    writePng(dir / "final.png", opaque(layers.final));
    writeExr(dir / "final.exr", layers.final);
    writePng(dir / "albedo.png", opaque(layers.albedo));
    writeExr(dir / "albedo.exr", layers.albedo);
    writePng(dir / "ssao.png", valueView(layers.ssao));
    writeExr(dir / "ssao.exr", layers.ssao);
    writePng(dir / "normal.png", normalView(layers.normal));
    writeExr(dir / "normal.exr", layers.normal);
    writeExr(dir / "distance.exr", layers.distance);
    // The fog apply's two inputs (docs/fog.md), as values: empty when the layers were not read.
    if (!layers.fogTransmittance.rgba.empty()) {
        writeExr(dir / "fog_transmittance.exr", layers.fogTransmittance);
        writePng(dir / "fog_transmittance.png", opaque(layers.fogTransmittance));
    }
    if (!layers.fogInscatter.rgba.empty()) {
        writeExr(dir / "fog_inscatter.exr", layers.fogInscatter);
        writePng(dir / "fog_inscatter.png", toneMappedView(layers.fogInscatter, exposure));
    }
    // The rain layer (docs/rain.md): premultiplied streak radiance, shown over black.
    if (!layers.rain.rgba.empty()) {
        writeExr(dir / "rain.exr", layers.rain);
        writePng(dir / "rain.png", toneMappedView(layers.rain, exposure));
    }
    writePng(dir / "sheet.png", contactSheet(layers, exposure));
}

nlohmann::json statsJson(const FrameStats& s) {
    nlohmann::json passes = nlohmann::json::object();
    for (const auto& t : s.gpuMs) passes[t.name] = t.ms;
    // The volumetric fog's passes together (their scopes are named "fog ..."; docs/fog.md).
    double fogMs = 0.0;
    for (const auto& t : s.gpuMs)
        if (t.name.starts_with("fog ")) fogMs += t.ms;
    // The sky's LUT passes ("sky ..."; docs/sky.md): present only on frames that recomputed them.
    // The aerial-perspective volume ("sky aerial", the air beyond the fog's range) runs every
    // frame with the atmosphere: its own figure, the air's.
    double skyMs = 0.0, airMs = 0.0;
    for (const auto& t : s.gpuMs) {
        if (t.name == "sky aerial")
            airMs += t.ms;
        else if (t.name.starts_with("sky "))
            skyMs += t.ms;
    }
    // GPU rain's passes together ("rain simulate", "rain draw"; docs/rain.md).
    double rainMs = 0.0;
    for (const auto& t : s.gpuMs)
        if (t.name.starts_with("rain ")) rainMs += t.ms;
    return {
        {"resolution", {{"width", s.width}, {"height", s.height}}},
        {"device", s.device},
        {"gpu_ms", passes},
        {"gpu_ms_total", s.gpuTotalMs},
        {"gpu_ms_fog", fogMs},
        {"gpu_ms_sky", skyMs},
        {"gpu_ms_air", airMs},
        {"gpu_ms_rain", rainMs},
        {"rain",
         {{"simulated", s.rain.simulated},
          {"drawn", s.rain.drawn},
          {"clusters_drawn", s.rain.clustersDrawn},
          {"capacity", s.rain.capacity},
          {"spawned", s.rain.spawned},
          {"masked", s.rain.masked},
          {"collided", s.rain.collided},
          {"splashes", s.rain.splashes},
          {"overflow", s.rain.overflow},
          {"path", s.rainPath}}},
        {"sectors",
         {{"resident", s.sectorsResident},
          {"uploaded", s.sectorsUploaded},
          {"reads_total", s.sectorReadsTotal}}},
        {"runtime_update_cpu_ms", s.runtimeUpdateMs},
        {"time_blend", {{"lo", s.timeBlend.lo}, {"hi", s.timeBlend.hi}, {"t", s.timeBlend.t}}},
        {"exposure", s.exposure},
        {"main_light",
         {{"direction", {s.lightDirection.x, s.lightDirection.y, s.lightDirection.z}},
          {"irradiance", {s.lightIrradiance.x, s.lightIrradiance.y, s.lightIrradiance.z}}}},
    };
}

} // namespace meridian::runtime
