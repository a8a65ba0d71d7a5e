// World AO's data: the world's top-down height field, blurred 7x7 (scene/heightfield.h), as an
// R32F texture the lighting pass reads (shaders/shared/worldao.h has the formula). Built once per
// world when the renderer is created; the settings are user-facing options with documented
// defaults (docs/renderer.md).
#pragma once

#include "gfx/gfx.h"
#include "scene/heightfield.h"
#include "shaders/shared/worldao.h"

namespace meridian::render {

struct WorldAoSettings {
    bool enabled = true;
    float texelSize = 1.0f;    // metres per height-field texel (before the 7x7 blur)
    float normalOffset = 1.5f; // metres the lookup moves along the normal's XY
    float bias = 0.5f;         // metres below the blurred height before occlusion starts
    float falloff = 10.0f;     // metres of depth for full occlusion
    float strength = 0.7f;     // occlusion at full depth (0..1): the sky light keeps 1 - strength
};

void validate(const WorldAoSettings& settings);

struct WorldAoTexture {
    HeightField blurred;
    gfx::Image height; // R32_SFLOAT, width x height of the field, row 0 = south
};

// Casts the height field over the scene's XY bounds (plus a margin of 4 texels), blurs it and
// uploads it.
WorldAoTexture createWorldAo(gfx::Context& ctx, const FlatScene& flat,
                             const WorldAoSettings& settings);
void destroy(gfx::Context& ctx, WorldAoTexture& ao);

shared::WorldAoConstants makeWorldAoConstants(const WorldAoTexture& ao,
                                              const WorldAoSettings& settings);

// The CPU evaluation (the same shared formula and bilinear weights as the shader).
float evaluateWorldAo(const HeightField& blurred, const WorldAoSettings& settings, vec3 p, vec3 n);

} // namespace meridian::render
