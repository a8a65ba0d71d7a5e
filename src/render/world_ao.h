// World AO's data: the world's top-down height field and its 7x7 blur, made by the baker and
// stored in the bake file (probes::WorldMaps, docs/bake-format.md "WAOM"), uploaded as an RG32F
// texture the lighting pass reads (shaders/shared/worldao.h has the formula). The settings are
// user-facing options with documented defaults (docs/renderer.md).
#pragma once

#include "core/heightfield.h"
#include "gfx/gfx.h"
#include "probes/bakefile.h"
#include "shaders/shared/frame.h"
#include "shaders/shared/worldao.h"

namespace meridian::render {

struct WorldAoSettings {
    bool enabled = true;
    float normalOffset = 1.5f; // metres the lookup moves along the normal's XY
    float bias = 0.5f;         // metres below the blurred height before occlusion starts
    float falloff = 10.0f;     // metres of depth for full occlusion
    float strength = 0.7f;     // occlusion at full depth (0..1): the sky light keeps 1 - strength
    // Rain exposure (shared/worldao.h rainExposureFromHeight): wetness is masked under overhangs.
    bool rainExposure = true;
    float rainBias = 0.25f; // metres of structure above a surface that do not shelter it
    float rainFade = 0.5f;  // metres of cover over which a surface goes from wet to dry
};

void validate(const WorldAoSettings& settings);

struct WorldAoTexture {
    HeightField blurred;
    HeightField top;   // the same grid unblurred: the topmost surface (rain exposure)
    gfx::Image height; // R32G32_SFLOAT, width x height of the field, row 0 = south:
                       // r = blurred (world AO), g = top (rain exposure)
};

// Uploads the bake's world-AO maps. A bake without them (maps.aoBlurred empty) gets a 1 x 1 map
// far below the world: no occlusion, every surface exposed to rain.
WorldAoTexture createWorldAo(gfx::Context& ctx, const probes::WorldMaps& maps,
                             const WorldAoSettings& settings);
void destroy(gfx::Context& ctx, WorldAoTexture& ao);

shared::WorldAoConstants makeWorldAoConstants(const WorldAoTexture& ao,
                                              const WorldAoSettings& settings);

// The texture as the shared kernels read it: r = blurred, g = top (the CPU copies of its texels).
shared::SharedTexture2D worldAoTexels(const WorldAoTexture& ao);

// The CPU evaluation of the lighting pass's world AO: the shader's own function
// (shared/worldao.h worldAoEvaluate) over the same texels; 1 when world AO is off.
float evaluateWorldAo(const WorldAoTexture& ao, const WorldAoSettings& settings, vec3 p, vec3 n);

// The G-buffer's rain-exposure constants (GBufferPush worldAoField, exposure, worldAoSize) for
// this texture; exposure.z is 0 when the settings turn the masking off.
void setRainExposure(shared::GBufferPush& push, const WorldAoTexture& ao,
                     const WorldAoSettings& settings);
// The CPU evaluation of the G-buffer's rain exposure at p: the shader's own function
// (shared/worldao.h rainExposureEvaluate) over the same texels; 1 when the masking is off.
float evaluateRainExposure(const WorldAoTexture& ao, const WorldAoSettings& settings, vec3 p);

} // namespace meridian::render
