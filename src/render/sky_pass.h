// The physically based sky (docs/sky.md): Hillaire's "A Scalable and Production Ready Sky and
// Atmosphere Rendering Technique" (EGSR 2020) as compute passes over small look-up tables:
//   1. transmittance      256 x 64   exp(-optical depth) to the top of the atmosphere
//                                    (shaders/sky_transmittance.comp.glsl);
//   2. multiple scatter   32 x 32    Psi_ms, all orders past the first (sky_multiscatter);
//   3. sky view           192 x 108  the sky's radiance from the camera's altitude, once for
//                                    the sun and once for the night light (sky_view);
//   4. ambient cube       6 faces    each face's irradiance integrated from the sky view
//                                    (sky_ambient), read back for the frame's constants;
//   5. aerial perspective 32^3       the air of the camera's frustum beyond the fog's range
//                                    (sky_aerial): view-dependent, recorded in the frame.
// 1 to 4 do not depend on the view direction: they are recomputed (in their own submission,
// timed) only when the atmosphere changes, a light moves by more than
// SkySettings::updateAngleDeg, or the camera's altitude by more than updateAltitudeM. The frame
// records 5 every frame (setAerialView, recordAerial). Compose reads the sky view and
// transmittance LUTs for the visible sky and the sun and moon discs, and the aerial volume.
//
// Lifecycle, the pass contract (render/pass.h): createSkyPass, configure, resize (nothing to do),
// record (the four LUT passes, each in its timer scope, every use declared with gfx/sync.h),
// destroy. update() is how the frame runs it: record() in a submission of its own when the inputs
// moved enough, then the ambient cubes read back (the frame's constants need them).
#pragma once

#include "core/math.h"
#include "core/weather.h"
#include "gfx/gfx.h"
#include "shaders/shared/atmosphere.h"

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace meridian::render {

// The overcast layer passes this fraction of the light it receives on as a uniform grey sky
// (docs/sky.md "Clouds").
inline constexpr float kCloudDiffuse = 0.5f;
// The night-sky floor (docs/sky.md): a uniform radiance for starlight and airglow added to the
// sky, so that a moonless night is never black: pi x it is about 1/30 of the full moon's 0.05.
inline constexpr vec3 kNightSkyFloorRadiance{0.00045f, 0.0005f, 0.0007f};

struct SkySettings {
    float updateAngleDeg = 0.25f;   // a light moving more than this recomputes the LUTs
    float updateAltitudeM = 100.0f; // so does the camera's altitude
};

// The sky's light sources: the sun (always; below the horizon it still lights the upper air at
// dusk) and the night light (the moon), each with its irradiance at the top of the atmosphere.
struct SkyInputs {
    AtmosphereParams atmosphere;
    vec3 sunDirection{0.0f, 0.0f, 1.0f};   // unit, the true sun (may be below the horizon)
    vec3 sunIrradiance{0.0f};              // at the top of the atmosphere
    vec3 nightDirection{0.0f, 0.0f, 1.0f}; // unit, the night light
    vec3 nightIrradiance{0.0f};            // at the top of the atmosphere; 0: no night light
    vec3 camera{0.0f};                     // world position (m); z is the altitude
    // The moon's disc in the visible sky (docs/sky.md "The moon"): not in any LUT, so a change
    // never recomputes them; written into the constants every frame (setMoonDisc).
    vec3 moonDirection{0.0f, 0.0f, -1.0f}; // unit, the moon's true position
    vec3 moonRadiance{0.0f};               // its lit face at the top of the atmosphere; 0: none
};

enum class SkyLut { Transmittance, MultiScatter, SkyViewSun, SkyViewNight, Aerial };

// The view the aerial-perspective volume is built for.
struct AerialView {
    mat4 invViewProj{1.0f};         // clip -> world
    vec3 camera{0.0f};              // world position (m)
    vec3 forward{0.0f, 1.0f, 0.0f}; // unit view direction
    float start = 0.0f;             // view depth (m) where the volume starts (the fog's range)
};

struct SkyPass {
    SkySettings settings;
    gfx::Shader transmittanceCs, multiScatterCs, viewCs, ambientCs, aerialCs;
    gfx::Pipeline transmittance, multiScatter, view, ambient, aerial;
    gfx::Image transmittanceLut;          // RGBA32F, SHADER_READ_ONLY_OPTIMAL between updates
    gfx::Image multiScatterLut;           // RGBA32F
    std::array<gfx::Image, 2> skyViewLut; // RGBA32F: 0 sun, 1 night light
    gfx::Image aerialVolume;              // RGBA32F 32^3: rgb in-scattering, a mean transmittance
    std::array<gfx::Buffer, 2> constantsUbo; // AtmosphereConstants per source, Upload
    std::array<gfx::Buffer, 2> cubeSsbo;     // vec4[6] per source, Readback
    std::array<shared::AtmosphereConstants, 2> constants{};
    std::array<std::array<vec3, 6>, 2> cubes{}; // ambient cube per source (irradiance)
    VkSampler linearSampler = VK_NULL_HANDLE;
    gfx::GpuTimer timer;
    bool valid = false; // the LUTs hold `last`
    SkyInputs last;
    uint32_t updates = 0;                                // LUT updates so far
    std::vector<std::pair<std::string, double>> timings; // GPU ms of the last update's passes
};

// Throws Error naming the setting and its allowed range.
void validate(const SkySettings& settings);
SkyPass createSkyPass(gfx::Context& ctx, const SkySettings& settings = {});
// New thresholds for the next needsUpdate (validated; the LUTs are kept).
void configure(gfx::Context& ctx, SkyPass& pass, const SkySettings& settings);
// The LUTs do not depend on the output extent: nothing to do.
void resize(gfx::Context& ctx, SkyPass& pass, VkExtent2D extent);
// Records the four LUT passes for pass.constants as written to constantsUbo (scopes "sky
// transmittance", "sky multiscatter", "sky view", "sky ambient"), leaving the cubes' buffers
// ready for the host to read after the submission finished. Without atmosphereLuts the first
// two are skipped: they depend on the atmosphere only, and the LUTs already hold it.
void record(VkCommandBuffer cmd, SkyPass& pass, gfx::GpuTimer* timer = nullptr,
            bool atmosphereLuts = true);
// Whether `in` differs from what the LUTs hold enough to recompute them.
bool needsUpdate(const SkyPass& pass, const SkyInputs& in);
// Recomputes every LUT and both ambient cubes in one submission and waits for it, when
// needsUpdate (or `force`); returns whether it ran. Its passes' GPU ms are in pass.timings.
bool update(gfx::Context& ctx, SkyPass& pass, const SkyInputs& in, bool force = false);
// The sky's ambient cube: both sources' cubes summed (irradiance, +X, -X, +Y, -Y, +Z, -Z).
std::array<vec3, 6> ambientCube(const SkyPass& pass);
// The sky under the overcast layer, after an update (docs/sky.md "Clouds"): writes the cover, the
// overcast radiance and the night-sky floor into the sun's constants (what compose draws) and
// returns the frame's ambient cube, (1 - cover) clear + cover overcast + floor.
std::array<vec3, 6> applyClouds(SkyPass& pass, const CloudState& clouds);
// The moon's disc for compose: writes `in`'s moon direction, radiance and kMoonAngularRadius into
// the sun's constants (what compose draws), every frame, after update.
void setMoonDisc(SkyPass& pass, const SkyInputs& in);
// The view of this frame's aerial-perspective volume: written into the sun's constants (with
// aerial.z = 1, which tells compose to apply it), every frame, after update.
void setAerialView(SkyPass& pass, const AerialView& view);
// Records the aerial-perspective volume for the constants as written (scope "sky aerial"),
// leaving it ready for compose's fragment shader.
void recordAerial(VkCommandBuffer cmd, SkyPass& pass, gfx::GpuTimer* timer = nullptr);
// A LUT's texels after an update (RGBA floats, rows bottom to top as stored).
std::vector<float> readSkyLut(gfx::Context& ctx, const SkyPass& pass, SkyLut lut);
void destroy(gfx::Context& ctx, SkyPass& pass);

} // namespace meridian::render
