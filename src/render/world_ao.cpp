#include "render/world_ao.h"

#include "core/error.h"
#include "scene/raytrace.h"

#include <cmath>

namespace meridian::render {

void validate(const WorldAoSettings& s) {
    if (!(s.texelSize >= 0.05f && s.texelSize <= 64.0f))
        fail("world AO: texel size {} m is outside 0.05..64", s.texelSize);
    if (!std::isfinite(s.normalOffset) || s.normalOffset < 0.0f)
        fail("world AO: normal offset {} m must be >= 0", s.normalOffset);
    if (!std::isfinite(s.bias)) fail("world AO: bias {} m must be finite", s.bias);
    if (!(s.falloff > 0.0f) || !std::isfinite(s.falloff))
        fail("world AO: falloff {} m must be > 0", s.falloff);
    if (!(s.strength >= 0.0f && s.strength <= 1.0f))
        fail("world AO: strength {} is outside 0..1", s.strength);
    if (!std::isfinite(s.rainBias)) fail("world AO: rain bias {} m must be finite", s.rainBias);
    if (!(s.rainFade > 0.0f) || !std::isfinite(s.rainFade))
        fail("world AO: rain fade {} m must be > 0", s.rainFade);
}

WorldAoTexture createWorldAo(gfx::Context& ctx, const FlatScene& flat,
                             const WorldAoSettings& settings, const World* alphaFrom) {
    validate(settings);
    WorldAoTexture ao;
    Aabb b = flat.bounds;
    if (!b.valid()) b.extend(vec3(0.0f));
    float texel = settings.texelSize;
    // Keep the texture within 4096 texels a side for very large worlds.
    const float side = std::max(b.extent().x, b.extent().y) + 8.0f * texel;
    if (side / texel > 4096.0f) texel = side / 4096.0f;
    const vec2 origin = vec2(b.min) - vec2(4.0f * texel);
    const vec2 size = vec2(b.extent()) + vec2(8.0f * texel);
    RayScene rays(flat, alphaFrom);
    ao.top = buildHeightField(rays, origin, size, texel);
    ao.blurred = blurHeightField7x7(ao.top);
    std::vector<float> texels(ao.top.heights.size() * 2);
    for (size_t i = 0; i < ao.top.heights.size(); ++i) {
        texels[2 * i] = ao.blurred.heights[i];
        texels[2 * i + 1] = ao.top.heights[i];
    }
    ao.height = gfx::createImage(ctx, {.format = VK_FORMAT_R32G32_SFLOAT,
                                       .width = ao.blurred.width,
                                       .height = ao.blurred.height,
                                       .usage = VK_IMAGE_USAGE_SAMPLED_BIT,
                                       .name = "world AO height"});
    // Row 0 of the field is the south edge and becomes image row 0 (v = 0): the shader fetches
    // by texel index, so no flip is involved.
    gfx::uploadImage(ctx, ao.height, texels.data(), texels.size() * sizeof(float),
                     VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    return ao;
}

void destroy(gfx::Context& ctx, WorldAoTexture& ao) {
    gfx::destroyImage(ctx, ao.height);
    ao = {};
}

shared::WorldAoConstants makeWorldAoConstants(const WorldAoTexture& ao, const WorldAoSettings& s) {
    shared::WorldAoConstants c{};
    c.field = vec4(ao.blurred.origin, float(ao.blurred.width) * ao.blurred.texelSize,
                   float(ao.blurred.height) * ao.blurred.texelSize);
    c.params = vec4(s.normalOffset, s.bias, s.falloff, s.strength);
    return c;
}

float evaluateWorldAo(const HeightField& blurred, const WorldAoSettings& s, vec3 p, vec3 n) {
    if (!s.enabled) return 1.0f;
    const vec2 xy = shared::worldAoLookup(p, n, s.normalOffset);
    return shared::worldAoFromHeight(blurred.sample(xy), p.z,
                                     vec4(s.normalOffset, s.bias, s.falloff, s.strength));
}

void setRainExposure(shared::GBufferPush& push, const WorldAoTexture& ao,
                     const WorldAoSettings& s) {
    push.worldAoField = makeWorldAoConstants(ao, s).field;
    push.exposure = vec4(s.rainBias, s.rainFade, s.rainExposure ? 1.0f : 0.0f, 0.0f);
    push.worldAoSize = glm::ivec4(int(ao.top.width), int(ao.top.height), 0, 0);
}

float evaluateRainExposure(const HeightField& top, const WorldAoSettings& s, vec3 p) {
    if (!s.rainExposure) return 1.0f;
    const vec4 field(top.origin, float(top.width) * top.texelSize,
                     float(top.height) * top.texelSize);
    const glm::ivec2 g0 =
        shared::worldAoFootprint(vec2(p), field, glm::ivec2(int(top.width), int(top.height)));
    float lowest = top.at(g0.x, g0.y);
    lowest = std::min(lowest, top.at(g0.x + 1, g0.y));
    lowest = std::min(lowest, top.at(g0.x, g0.y + 1));
    lowest = std::min(lowest, top.at(g0.x + 1, g0.y + 1));
    return shared::rainExposureFromHeight(lowest, p.z, vec4(s.rainBias, s.rainFade, 0.0f, 0.0f));
}

} // namespace meridian::render
