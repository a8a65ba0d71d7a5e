#include "render/world_ao.h"

#include "core/error.h"

#include <cmath>

namespace meridian::render {

void validate(const WorldAoSettings& s) {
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

WorldAoTexture createWorldAo(gfx::Context& ctx, const probes::WorldMaps& maps,
                             const WorldAoSettings& settings) {
    validate(settings);
    WorldAoTexture ao;
    if (maps.aoBlurred.heights.empty()) {
        HeightField none;
        none.width = none.height = 1;
        none.origin = vec2(-1.0e6f);
        none.texelSize = 2.0e6f;
        none.minZ = -1.0e6f;
        none.heights = {-1.0e6f};
        ao.top = ao.blurred = none;
    } else {
        ao.blurred = maps.aoBlurred;
        ao.top = maps.aoTop;
        if (ao.top.width != ao.blurred.width || ao.top.height != ao.blurred.height)
            fail("world AO: the top and blurred height maps differ in size");
    }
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
    gfx::uploadImage(ctx, ao.height, texels.data(), texels.size() * sizeof(float));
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

shared::SharedTexture2D worldAoTexels(const WorldAoTexture& ao) {
    // The GPU image interleaves (blurred, top) per texel; the CPU keeps them as two grids of the
    // same size, which the kernel reads as the r and g components.
    return shared::sharedTexturePlanes(ao.blurred.heights.data(), ao.top.heights.data(),
                                       int(ao.blurred.width), int(ao.blurred.height));
}

float evaluateWorldAo(const WorldAoTexture& ao, const WorldAoSettings& s, vec3 p, vec3 n) {
    const shared::WorldAoConstants c = makeWorldAoConstants(ao, s);
    const glm::ivec4 size(int(ao.blurred.width), int(ao.blurred.height), s.enabled ? 1 : 0, 0);
    return shared::worldAoEvaluate(worldAoTexels(ao), size, c.field, c.params, p, n);
}

void setRainExposure(shared::GBufferPush& push, const WorldAoTexture& ao,
                     const WorldAoSettings& s) {
    push.worldAoField = makeWorldAoConstants(ao, s).field;
    push.exposure = vec4(s.rainBias, s.rainFade, s.rainExposure ? 1.0f : 0.0f, 0.0f);
    push.worldAoSize = glm::ivec4(int(ao.top.width), int(ao.top.height), 0, 0);
}

float evaluateRainExposure(const WorldAoTexture& ao, const WorldAoSettings& s, vec3 p) {
    shared::GBufferPush push{};
    setRainExposure(push, ao, s);
    return shared::rainExposureEvaluate(worldAoTexels(ao), glm::ivec2(push.worldAoSize),
                                        push.worldAoField, push.exposure, p);
}

} // namespace meridian::render
