// World AO's data: the world's top-down height field, blurred 7x7 (scene/heightfield.h), as an
// R32F texture the lighting pass reads (shaders/shared/worldao.h has the formula). Built once per
// world when the renderer is created; the settings are user-facing options with documented
// defaults (docs/renderer.md).
#pragma once

#include "gfx/gfx.h"
#include "scene/heightfield.h"
#include "shaders/shared/frame.h"
#include "shaders/shared/worldao.h"

namespace meridian::render {

struct WorldAoSettings {
    bool enabled = true;
    float texelSize = 1.0f;    // metres per height-field texel (before the 7x7 blur)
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

// Casts the height field over the scene's XY bounds (plus a margin of 4 texels), blurs it and
// uploads it. With `alphaFrom` (the world `flat` came from) alpha-masked surfaces are cut out.
WorldAoTexture createWorldAo(gfx::Context& ctx, const FlatScene& flat,
                             const WorldAoSettings& settings, const World* alphaFrom = nullptr);
void destroy(gfx::Context& ctx, WorldAoTexture& ao);

shared::WorldAoConstants makeWorldAoConstants(const WorldAoTexture& ao,
                                              const WorldAoSettings& settings);

// The CPU evaluation (the same shared formula and bilinear weights as the shader).
float evaluateWorldAo(const HeightField& blurred, const WorldAoSettings& settings, vec3 p, vec3 n);

// The G-buffer's rain-exposure constants (GBufferPush worldAoField, exposure, worldAoSize) for
// this texture; exposure.z is 0 when the settings turn the masking off.
void setRainExposure(shared::GBufferPush& push, const WorldAoTexture& ao,
                     const WorldAoSettings& settings);
// The CPU evaluation of the G-buffer's rain exposure at p (shared/worldao.h: the lowest of the 4
// texels of the footprint, then rainExposureFromHeight); 1 when the masking is off.
float evaluateRainExposure(const HeightField& top, const WorldAoSettings& settings, vec3 p);

} // namespace meridian::render
