// Volumetric fog against closed forms: the shared header on the CPU (the Henyey-Greenstein
// phase function integrates to 1, the slice distribution inverts, the per-slice integral sums to
// the closed form for any slice count), and the GPU passes on read-back froxels and pixels (a
// homogeneous medium gives exp(-sigma_t d) and (sigma_s / sigma_t) L_in (1 - exp(-sigma_t d));
// 64 and 128 slices agree; the density follows the height fog, noise, wind and boxes; a box casts
// a volumetric shadow where the geometry says; point and spot lights light their froxels).
#include "render/atmosphere.h"
#include "render/atmosphere_reference.h"
#include "render/cascades.h"
#include "render/fog_pass.h"
#include "render/frame.h"
#include "render/scene_gpu.h"
#include "render/shadow_pass.h"
#include "render/sky_pass.h"
#include "shaders/shared/fog.h"
#include "shaders/shared/sky.h"

#include "core/error.h"
#include "core/file.h"
#include "core/weather.h"
#include "gfx/testing.h"
#include "test_scenes.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <optional>

using namespace meridian;
using namespace meridian::render;
namespace sh = meridian::shared;

namespace {

// ---- CPU helpers ---------------------------------------------------------------------------

vec3 froxelDirection(const sh::FogConstants& c, int x, int y) {
    return sh::fogRayDirection(c.invViewProj, vec3(c.camera),
                               sh::fogFroxelUv(glm::ivec3(x, y, 0), glm::ivec3(c.grid)));
}

// The froxel's sample point (at the slice's jittered depth, as the passes place it).
vec3 froxelPoint(const sh::FogConstants& c, int x, int y, int k) {
    const float t = (float(k) + c.noise.z) / float(c.grid.z);
    return sh::fogPointAtDepth(vec3(c.camera), vec3(c.forward), froxelDirection(c, x, y),
                               sh::fogSliceDepth(t, c.camera.w, c.forward.w));
}

// Distance along the froxel column's ray to the far boundary of slice k.
float froxelFarDistance(const sh::FogConstants& c, int x, int y, int k) {
    const float z = sh::fogSliceDepth(float(k + 1) / float(c.grid.z), c.camera.w, c.forward.w);
    return z / glm::dot(froxelDirection(c, x, y), vec3(c.forward));
}

size_t texel(const sh::FogConstants& c, int x, int y, int k) {
    return (size_t(k) * size_t(c.grid.y) + size_t(y)) * size_t(c.grid.x) + size_t(x);
}

// The phase-weighted incident radiance of a medium lit by the main light (unshadowed) and the sky.
vec3 incidentRadiance(const sh::FogConstants& c, vec3 v) {
    return sh::fogPhaseHG(glm::dot(vec3(c.lightDirection), v), c.absorption.w) *
               vec3(c.lightIrradiance) +
           vec3(c.ambient);
}

float relativeError(float got, float expected, float floor = 1e-6f) {
    return std::abs(got - expected) / std::max(std::abs(expected), floor);
}

// A homogeneous medium (no height falloff, no noise), lit by a main light outside the view and
// a sky, seen by a camera looking north.
FogInputs homogeneousInputs() {
    FogInputs in;
    in.camera.position = vec3(0.0f, 0.0f, 2.0f);
    in.camera.target = vec3(0.0f, 10.0f, 2.0f);
    in.aspect = 16.0f / 9.0f;
    in.fog.scattering = vec3(0.020f, 0.024f, 0.028f);
    in.fog.absorption = vec3(0.010f, 0.006f, 0.002f); // grey extinction 0.03 / m
    in.fog.heightFalloff = 0.0f;
    in.fog.anisotropy = 0.5f;
    in.lightDirection = glm::normalize(vec3(1.0f, 0.2f, 0.5f));
    in.lightIrradiance = vec3(2.0f, 1.8f, 1.5f);
    in.sky = {vec3(0.3f), vec3(0.28f), vec3(0.32f), vec3(0.3f), vec3(0.4f, 0.45f, 0.5f),
              vec3(0.05f)};
    return in;
}

FogSettings smallGrid(uint32_t slices) {
    FogSettings s;
    s.width = 32;
    s.height = 18;
    s.slices = slices;
    s.temporal = false;
    return s;
}

class Fog : public gfx::testing::GpuTest {};

} // namespace

// ---- The shared header on the CPU ----------------------------------------------------------

TEST(FogMath, HenyeyGreensteinIntegratesToOneOverTheSphere) {
    for (float g : {-0.9f, -0.5f, 0.0f, 0.3f, 0.65f, 0.9f}) {
        // Over the sphere, d omega = 2 pi d(cos theta); the midpoint rule in cos theta.
        const int n = 400000;
        double integral = 0.0, meanCosine = 0.0;
        for (int i = 0; i < n; ++i) {
            const double mu = -1.0 + (double(i) + 0.5) * 2.0 / n;
            const double p = sh::fogPhaseHG(float(mu), g);
            integral += 2.0 * M_PI * p * 2.0 / n;
            meanCosine += 2.0 * M_PI * p * mu * 2.0 / n;
        }
        EXPECT_NEAR(integral, 1.0, 1e-4) << "g = " << g;
        // The mean cosine of Henyey-Greenstein is g itself.
        EXPECT_NEAR(meanCosine, g, 1e-3) << "g = " << g;
    }
    EXPECT_NEAR(sh::fogPhaseHG(0.3f, 0.0f), 1.0 / (4.0 * M_PI), 1e-7);
    // Forward scattering: brighter towards the light than away from it.
    EXPECT_GT(sh::fogPhaseHG(1.0f, 0.65f), 50.0f * sh::fogPhaseHG(-1.0f, 0.65f));
}

TEST(FogMath, SliceDistributionIsExponentialAndInverts) {
    const float range = 100.0f, curve = 4.0f;
    EXPECT_FLOAT_EQ(sh::fogSliceDepth(0.0f, range, curve), 0.0f);
    EXPECT_NEAR(sh::fogSliceDepth(1.0f, range, curve), range, 1e-3f);
    float previous = 0.0f, previousThickness = 0.0f;
    for (int k = 1; k <= 64; ++k) {
        const float z = sh::fogSliceDepth(float(k) / 64.0f, range, curve);
        EXPECT_NEAR(sh::fogSliceCoord(z, range, curve), float(k) / 64.0f, 1e-5f);
        const float thickness = z - previous;
        EXPECT_GT(thickness, previousThickness); // slices grow with depth
        // ... by a constant ratio: (z_k+1 + n) / (z_k + n) = (1 + R / n)^(1/N).
        if (k > 1) {
            EXPECT_NEAR(thickness / previousThickness, std::pow(26.0f, 1.0f / 64.0f), 1e-3f);
        }
        previous = z;
        previousThickness = thickness;
    }
    EXPECT_NEAR(sh::fogSliceDepth(1.0f / 64.0f, range, curve), 0.209f, 0.001f);
}

TEST(FogMath, PerSliceIntegralSumsToTheClosedFormForAnySliceCount) {
    const float sigmaS = 0.02f, sigmaT = 0.05f, radiance = 1.7f, distance = 80.0f;
    const double closedT = std::exp(-double(sigmaT) * distance);
    const double closedS = sigmaS / sigmaT * radiance * (1.0 - closedT);
    for (int slices : {1, 3, 64, 128, 1000}) {
        double scattering = 0.0, transmittance = 1.0;
        float near = 0.0f;
        for (int k = 0; k < slices; ++k) {
            // Uneven slices, as the exponential distribution makes them.
            const float far =
                distance * sh::fogSliceDepth(float(k + 1) / float(slices), 1.0f, 0.1f);
            const float len = far - near;
            near = far;
            scattering += transmittance * sh::fogSliceIntegral(sigmaS * radiance, sigmaT, len);
            transmittance *= std::exp(-double(sigmaT) * len);
        }
        EXPECT_NEAR(transmittance, closedT, 1e-5 * closedT + 1e-7) << slices << " slices";
        EXPECT_NEAR(scattering, closedS, 1e-4 * closedS) << slices << " slices";
    }
    // A vanishing medium integrates S * len without cancellation.
    EXPECT_NEAR(sh::fogSliceIntegral(2.0f, 1e-9f, 3.0f), 6.0f, 1e-5f);
    const vec4 froxel(0.1f, 0.2f, 0.3f, 0.5f);
    const vec3 fogged = sh::fogApply(vec3(1.0f, 0.5f, 0.0f), froxel);
    EXPECT_NEAR(fogged.x, 0.6f, 1e-6f);
    EXPECT_NEAR(fogged.y, 0.45f, 1e-6f);
    EXPECT_NEAR(fogged.z, 0.3f, 1e-6f);
}

// The sky behind the volume (compose): the sky-view radiance holds the air of the range,
// S_a + T_a L_beyond; fogSkyBeyondRange recovers L_beyond. The radiance here is built by a
// 20000-step numerical march of a uniform medium, not by the closed form under test.
TEST(FogMath, SkyBeyondTheRangeTakesTheRangesAirOut) {
    const vec3 source(2e-4f, 4e-4f, 9e-4f);     // per metre
    const vec3 sigmaT(6e-4f, 1.4e-3f, 3.4e-3f); // per metre
    const vec3 beyond(0.05f, 0.09f, 0.2f);
    const float dist = 400.0f;
    const int n = 20000;
    const double dx = double(dist) / n;
    vec3 sky(0.0f);
    for (int ch = 0; ch < 3; ++ch) {
        double s = 0.0;
        for (int i = 0; i < n; ++i)
            s += double(source[ch]) * std::exp(-double(sigmaT[ch]) * (i + 0.5) * dx) * dx;
        sky[ch] = float(s + std::exp(-double(sigmaT[ch]) * dist) * double(beyond[ch]));
    }
    const vec3 got = sh::fogSkyBeyondRange(sky, source, sigmaT, dist);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(got[ch], beyond[ch], 1e-4f * beyond[ch] + 1e-6f);
    // A sky dimmer than the range's own air gives 0, never a negative radiance.
    EXPECT_EQ(sh::fogSkyBeyondRange(vec3(0.0f), source, sigmaT, dist), vec3(0.0f));
}

TEST(FogMath, WeatherPresetsCarryNoiseAndWindOptionally) {
    // The shipped fog preset: morning harbour mist, drifting in a light breeze.
    const WeatherState morning = evaluate(loadWeather("fog"), 6.5);
    EXPECT_GT(morning.fog.noise, 0.2f);
    EXPECT_GT(glm::length(morning.fog.wind), 0.5f);
    EXPECT_GT(morning.fog.noiseScale, 1.0f);
    // A preset without them: smooth fog in still air (what every preset meant before).
    const WeatherState clear = evaluate(loadWeather("clear"), 10.0);
    EXPECT_EQ(clear.fog.noise, 0.0f);
    EXPECT_EQ(clear.fog.noiseScale, 16.0f);
    EXPECT_EQ(clear.fog.wind, vec3(0.0f));
    // Bad values name the file and the field.
    nlohmann::json j = nlohmann::json::parse(readTextFile(dataPath("weather/fog.json")));
    j["fog"]["noise"] = 1.5;
    try {
        parseWeather(j.dump(), "fog.json");
        ADD_FAILURE() << "noise 1.5 was accepted";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind("fog.json: fog.noise: value 1.5 outside [0, 1]", 0),
                  0u)
            << e.what();
    }
    j["fog"]["noise"] = 0.3;
    j["fog"]["noise_scale"] = 0;
    EXPECT_THROW(parseWeather(j.dump(), "fog.json"), Error);
}

TEST(FogMath, SettingsAreValidated) {
    FogSettings s;
    s.slices = 0;
    EXPECT_THROW(validate(s), Error);
    s = {};
    s.range = -5.0f;
    EXPECT_THROW(validate(s), Error);
    s = {};
    s.anisotropy = 1.0f;
    EXPECT_THROW(validate(s), Error);
    s = {};
    s.boxes.push_back({Aabb{vec3(1.0f), vec3(0.0f)}, 1.0f, 1.0f});
    EXPECT_THROW(validate(s), Error);
    EXPECT_NO_THROW(validate(FogSettings{}));
}

// ---- The passes on the GPU -----------------------------------------------------------------

TEST_F(Fog, HomogeneousMediumMatchesTheClosedFormAtFroxelsAndPixels) {
    FogPass pass = createFogPass(ctx(), smallGrid(64));
    const FogInputs in = homogeneousInputs();
    gfx::submitOnce(ctx(), [&](VkCommandBuffer cmd) { record(cmd, pass, in); });
    const sh::FogConstants& c = pass.constants;
    const std::vector<float> v = readFogVolume(ctx(), pass, FogVolume::Integrated);
    const vec3 sigmaS = in.fog.scattering;
    const float sigmaT = in.fog.extinction().x;

    float worstT = 0.0f, worstS = 0.0f;
    for (int k = 0; k < c.grid.z; ++k)
        for (int y = 0; y < c.grid.y; ++y)
            for (int x = 0; x < c.grid.x; ++x) {
                const float d = froxelFarDistance(c, x, y, k);
                const float t = std::exp(-sigmaT * d);
                const vec3 s =
                    sigmaS / sigmaT * incidentRadiance(c, froxelDirection(c, x, y)) * (1.0f - t);
                const float* got = &v[4 * texel(c, x, y, k)];
                worstT = std::max(worstT, relativeError(got[3], t));
                for (int ch = 0; ch < 3; ++ch)
                    worstS = std::max(worstS, relativeError(got[ch], s[ch], 1e-4f));
            }
    EXPECT_LT(worstT, 0.01f) << "transmittance";
    EXPECT_LT(worstS, 0.01f) << "in-scattering";

    // Pixels: surfaces at known distances (and the sky) through the apply function.
    const uint32_t w = 64, h = 36;
    std::vector<float> positions(w * h * 4), colours(w * h * 4);
    std::vector<float> distance(w * h);
    for (uint32_t py = 0; py < h; ++py)
        for (uint32_t px = 0; px < w; ++px) {
            const size_t i = py * w + px;
            const vec2 uv((float(px) + 0.5f) / float(w), (float(py) + 0.5f) / float(h));
            const vec3 dir = sh::fogRayDirection(c.invViewProj, vec3(c.camera), uv);
            const bool sky = (px + 3 * py) % 7 == 0;
            // View depths from 8 m to 92 m; the sky is fogged to the end of the range.
            const float viewDepth =
                sky ? c.camera.w : 8.0f + 84.0f * float((px * 13 + py * 29) % 97) / 96.0f;
            distance[i] = viewDepth / glm::dot(dir, vec3(c.forward));
            const vec3 p = vec3(c.camera) + dir * distance[i];
            positions[4 * i + 0] = p.x;
            positions[4 * i + 1] = p.y;
            positions[4 * i + 2] = p.z;
            positions[4 * i + 3] = sky ? 0.0f : distance[i];
            colours[4 * i + 0] = 0.3f;
            colours[4 * i + 1] = 0.5f + 0.3f * float(px) / float(w);
            colours[4 * i + 2] = 0.7f;
            colours[4 * i + 3] = 1.0f;
        }
    auto image = [&](const char* name) {
        return gfx::createImage(ctx(), {.format = VK_FORMAT_R32G32B32A32_SFLOAT,
                                        .width = w,
                                        .height = h,
                                        .usage = VK_IMAGE_USAGE_STORAGE_BIT,
                                        .name = name});
    };
    gfx::Image posImage = image("positions"), colourImage = image("colours");
    gfx::Image result = image("fogged"), fogOut = image("fog texel");
    gfx::uploadImage(ctx(), posImage, positions.data(), positions.size() * 4,
                     VK_IMAGE_LAYOUT_GENERAL);
    gfx::uploadImage(ctx(), colourImage, colours.data(), colours.size() * 4,
                     VK_IMAGE_LAYOUT_GENERAL);
    // recordApply declares its uses of the four images (gfx/sync.h).
    enableFogApply(ctx(), pass);
    gfx::submitOnce(ctx(), [&](VkCommandBuffer cmd) {
        recordApply(cmd, pass, posImage, colourImage, result, fogOut);
    });
    const std::vector<float> fogged = gfx::readImageFloat(ctx(), result);
    const std::vector<float> texels = gfx::readImageFloat(ctx(), fogOut);
    float worstPixel = 0.0f, worstPixelT = 0.0f;
    int checked = 0;
    for (uint32_t py = 0; py < h; ++py)
        for (uint32_t px = 0; px < w; ++px) {
            const vec2 uv((float(px) + 0.5f) / float(w), (float(py) + 0.5f) / float(h));
            // Outside the outermost froxel centres the volume is clamped, not extrapolated.
            if (uv.x < 0.5f / float(c.grid.x) || uv.x > 1.0f - 0.5f / float(c.grid.x) ||
                uv.y < 0.5f / float(c.grid.y) || uv.y > 1.0f - 0.5f / float(c.grid.y))
                continue;
            const size_t i = py * w + px;
            const vec3 dir = sh::fogRayDirection(c.invViewProj, vec3(c.camera), uv);
            const float t = std::exp(-sigmaT * distance[i]);
            const vec3 s = sigmaS / sigmaT * incidentRadiance(c, dir) * (1.0f - t);
            const vec3 colour(colours[4 * i], colours[4 * i + 1], colours[4 * i + 2]);
            const vec3 expected = colour * t + s;
            worstPixelT = std::max(worstPixelT, relativeError(texels[4 * i + 3], t));
            for (int ch = 0; ch < 3; ++ch) {
                worstPixel =
                    std::max(worstPixel, relativeError(fogged[4 * i + size_t(ch)], expected[ch]));
                worstPixel = std::max(worstPixel, relativeError(texels[4 * i + size_t(ch)], s[ch]));
            }
            ++checked;
        }
    EXPECT_GT(checked, 1500);
    EXPECT_LT(worstPixelT, 0.01f) << "transmittance at pixels";
    EXPECT_LT(worstPixel, 0.01f) << "fogged colour and in-scattering at pixels";
    for (gfx::Image* img : {&posImage, &colourImage, &result, &fogOut})
        gfx::destroyImage(ctx(), *img);
    destroy(ctx(), pass);
}

// The air's expected froxels: a uniform medium (the fog's and the air's coefficients summed)
// in closed form, (S / sigma_t) (1 - exp(-sigma_t d)) and exp(-sigma_t d) per channel, the
// stored transmittance their mean.
void expectUniformAirAndFog(const std::vector<float>& v, const sh::FogConstants& c,
                            const FogInputs& in, const char* what,
                            std::optional<vec3> airMs = std::nullopt, float tolerance = 0.01f) {
    const vec3 sigmaF = in.fog.extinction();
    float worstT = 0.0f, worstS = 0.0f;
    for (int k = 0; k < c.grid.z; ++k)
        for (int y = 0; y < c.grid.y; ++y)
            for (int x = 0; x < c.grid.x; ++x) {
                const vec3 dir = froxelDirection(c, x, y);
                const sh::MediumSample m =
                    sh::fogAirMedium(c.airRayleigh, c.airMie, c.airExtinction, c.airAbsorption,
                                     froxelPoint(c, x, y, k));
                const vec3 src =
                    in.fog.scattering * incidentRadiance(c, dir) +
                    sh::fogAirSource(m, glm::dot(vec3(c.lightDirection), dir), c.airExtinction.w,
                                     vec3(c.lightIrradiance), airMs.value_or(vec3(c.ambient)));
                const vec3 sigmaT = sigmaF + m.extinction;
                const vec3 t = glm::exp(-sigmaT * froxelFarDistance(c, x, y, k));
                const vec3 expected = src / sigmaT * (vec3(1.0f) - t);
                const float* got = &v[4 * texel(c, x, y, k)];
                worstT = std::max(worstT, relativeError(got[3], (t.x + t.y + t.z) / 3.0f));
                for (int ch = 0; ch < 3; ++ch)
                    worstS = std::max(worstS, relativeError(got[ch], expected[ch], 1e-4f));
            }
    EXPECT_LT(worstT, 0.01f) << what << ": transmittance";
    EXPECT_LT(worstS, tolerance) << what << ": in-scattering";
}

// Aerial perspective (docs/fog.md "Air"): the atmosphere's air in the froxel medium. A thick
// (x 300), uniform (scale heights of 10^6 km) Earth air, so that the GPU's half floats resolve
// it within the 100 m range: alone, with the fog, and the fog alone each match the closed form
// of the summed medium, and the transmittances multiply (the fog is grey, so the stored mean
// of the channels multiplies exactly).
TEST_F(Fog, AirJoinsTheFogAsOneMediumAndTheirTransmittancesMultiply) {
    FogInputs base = homogeneousInputs();
    sh::AtmosphereConstants a =
        makeAtmosphereConstants({}, base.lightDirection, base.camera.position);
    for (vec4* v : {&a.rayleighScatter, &a.mieScatter, &a.mieExtinction})
        *v = vec4(vec3(*v) * 300.0f, v->w);
    a.rayleighScatter.w = a.mieScatter.w = 1e6f;
    auto run = [&](bool fog, bool air, sh::FogConstants& c) {
        FogInputs in = base;
        if (!fog) in.fog.scattering = in.fog.absorption = vec3(0.0f);
        if (air) in.atmosphere = a;
        FogPass pass = createFogPass(ctx(), smallGrid(32));
        gfx::submitOnce(ctx(), [&](VkCommandBuffer cmd) { record(cmd, pass, in); });
        c = pass.constants;
        std::vector<float> v = readFogVolume(ctx(), pass, FogVolume::Integrated);
        expectUniformAirAndFog(v, c, in, fog ? (air ? "fog and air" : "fog") : "air");
        destroy(ctx(), pass);
        return v;
    };
    sh::FogConstants cAir{}, cFog{}, cBoth{};
    const std::vector<float> air = run(false, true, cAir);
    const std::vector<float> fog = run(true, false, cFog);
    const std::vector<float> both = run(true, true, cBoth);
    // The air is there and is not grey: Rayleigh scatters blue more than red.
    EXPECT_GT(cAir.airRayleigh.z, 5.0f * cAir.airRayleigh.x);
    EXPECT_EQ(cFog.airRayleigh.w, 0.0f);
    float worst = 0.0f, minT = 1.0f;
    for (size_t i = 3; i < both.size(); i += 4) {
        worst = std::max(worst, relativeError(both[i], air[i] * fog[i]));
        minT = std::min(minT, air[i]);
    }
    EXPECT_LT(minT, 0.7f) << "the thick air must attenuate over the range";
    EXPECT_LT(worst, 0.01f) << "T(fog and air) = T(fog) T(air)";
}

// The air's multiply-scattered light comes from the sky pass's multiple-scattering LUT, not the
// ambient cube (Hillaire 2020, equation 11; docs/fog.md "Air"): the thick uniform air above, no
// fog and no main light, so that all its light is sigma_s Psi_ms E, against Psi_ms of the CPU
// reference (render/atmosphere_reference.h, the paper's integrals with twice the steps) at the
// ground for the sun at a texel column of the LUT. The ambient cube is made 10 x brighter than
// the sky, so that taking it instead would fail.
TEST_F(Fog, AirsMultipleScatteringComesFromTheLutAndMatchesTheReference) {
    FogInputs in = homogeneousInputs();
    in.fog.scattering = in.fog.absorption = vec3(0.0f);
    in.lightIrradiance = vec3(0.0f);
    const float muS = 2.0f * 24.0f / float(sh::kMultiScatterLutSize - 1) - 1.0f;
    const vec3 sun(std::sqrt(1.0f - muS * muS), 0.0f, muS);
    in.lightDirection = sun;
    SkyPass sky = createSkyPass(ctx());
    SkyInputs skyIn;
    skyIn.sunDirection = sun;
    skyIn.sunIrradiance = vec3(kSunIrradianceTop);
    skyIn.camera = in.camera.position;
    ASSERT_TRUE(update(ctx(), sky, skyIn));
    applyClouds(sky, CloudState{});
    sh::AtmosphereConstants a = sky.constants[0];
    for (vec4* v : {&a.rayleighScatter, &a.mieScatter, &a.mieExtinction})
        *v = vec4(vec3(*v) * 300.0f, v->w);
    a.rayleighScatter.w = a.mieScatter.w = 1e6f;
    in.atmosphere = a;
    in.skyPass = &sky;
    in.sky.fill(vec3(10.0f * sh::kSharedPi) * sky.cubes[0][sh::kSkyCubePosZ]);

    FogPass pass = createFogPass(ctx(), smallGrid(32));
    gfx::submitOnce(ctx(), [&](VkCommandBuffer cmd) { record(cmd, pass, in); });
    const sh::FogConstants c = pass.constants;
    const std::vector<float> v = readFogVolume(ctx(), pass, FogVolume::Integrated);
    EXPECT_EQ(c.airSun.w, 1.0f);
    const AtmosphereReference ref(sky.constants[0]);
    const vec3 psi = ref.multiScatterDirect(0.001f, muS);
    const vec3 ms = psi * kSunIrradianceTop + kNightSkyFloorRadiance;
    std::printf("air Psi_ms at the ground, mu_s %.3f: %.5f %.5f %.5f (ambient instead: %.5f)\n",
                muS, psi.x, psi.y, psi.z, c.ambient.z);
    EXPECT_GT(c.ambient.z, 3.0f * ms.z) << "the ambient cube must differ from the LUT's light";
    expectUniformAirAndFog(v, c, in, "air's multiple scattering", ms, 0.03f);
    destroy(ctx(), pass);
    destroy(ctx(), sky);
}

// The air's height profiles on a tiny volume (8 x 6 x 16), read back and checked against the
// CPU evaluation of the same shared functions, accumulated front to back per froxel column:
// the Earth's air x 300 with scale heights of 20 m (Rayleigh) and 6 m (Mie) and a camera 3 m up
// looking 30 degrees down, so the density varies across the volume.
TEST_F(Fog, AirFollowsItsHeightProfilesAtEveryFroxel) {
    FogInputs in = homogeneousInputs();
    in.fog.scattering = in.fog.absorption = vec3(0.0f);
    in.camera.position = vec3(0.0f, 0.0f, 3.0f);
    in.camera.target = vec3(0.0f, 10.0f, 3.0f - 10.0f * std::tan(glm::radians(30.0f)));
    sh::AtmosphereConstants a = makeAtmosphereConstants({}, in.lightDirection, in.camera.position);
    for (vec4* v : {&a.rayleighScatter, &a.mieScatter, &a.mieExtinction})
        *v = vec4(vec3(*v) * 300.0f, v->w);
    a.rayleighScatter.w = 0.020f;
    a.mieScatter.w = 0.006f;
    in.atmosphere = a;
    FogSettings settings = smallGrid(16);
    settings.width = 8;
    settings.height = 6;
    settings.range = 40.0f;
    FogPass pass = createFogPass(ctx(), settings);
    gfx::submitOnce(ctx(), [&](VkCommandBuffer cmd) { record(cmd, pass, in); });
    const sh::FogConstants& c = pass.constants;
    const std::vector<float> v = readFogVolume(ctx(), pass, FogVolume::Integrated);
    float worstT = 0.0f, worstS = 0.0f, minT = 1.0f;
    for (int y = 0; y < c.grid.y; ++y)
        for (int x = 0; x < c.grid.x; ++x) {
            const vec3 dir = froxelDirection(c, x, y);
            vec3 scattering(0.0f), transmittance(1.0f);
            float near = 0.0f;
            for (int k = 0; k < c.grid.z; ++k) {
                const sh::MediumSample m =
                    sh::fogAirMedium(c.airRayleigh, c.airMie, c.airExtinction, c.airAbsorption,
                                     froxelPoint(c, x, y, k));
                const vec3 src =
                    sh::fogAirSource(m, glm::dot(vec3(c.lightDirection), dir), c.airExtinction.w,
                                     vec3(c.lightIrradiance), vec3(c.ambient));
                const float far = froxelFarDistance(c, x, y, k);
                scattering += transmittance * sh::fogSliceIntegral3(src, m.extinction, far - near);
                transmittance *= sh::fogSliceTransmittance3(m.extinction, far - near);
                near = far;
                const float* got = &v[4 * texel(c, x, y, k)];
                const float t = sh::fogStoredTransmittance(transmittance);
                worstT = std::max(worstT, relativeError(got[3], t));
                minT = std::min(minT, t);
                for (int ch = 0; ch < 3; ++ch)
                    worstS = std::max(worstS, relativeError(got[ch], scattering[ch], 1e-4f));
            }
        }
    EXPECT_LT(worstT, 0.01f) << "transmittance";
    EXPECT_LT(worstS, 0.01f) << "in-scattering";
    EXPECT_LT(minT, 0.9f) << "the air near the ground must attenuate";
    destroy(ctx(), pass);
}

TEST_F(Fog, HomogeneousPresetFileGivesTheClosedForm) {
    // A preset that gives the medium by its coefficients per metre, with no height falloff and
    // no noise (data/weather/media/homogeneous_mist.json), lit by its own hour's sky and a sun
    // outside the view: every froxel is the closed form of that medium.
    const WeatherState w =
        evaluate(loadWeather(dataPath("weather/media/homogeneous_mist.json").string()), 10.0);
    ASSERT_EQ(w.fog.heightFalloff, 0.0f);
    ASSERT_EQ(w.fog.noise, 0.0f);
    const vec3 sigmaT3 = w.fog.extinction();
    ASSERT_NEAR(sigmaT3.x, sigmaT3.z, 1e-6f) << "the example medium has grey extinction";
    FogInputs in = homogeneousInputs();
    in.fog = w.fog;
    in.lightIrradiance = w.mainLightIrradiance();
    in.sky = w.sky.faces;
    FogPass pass = createFogPass(ctx(), smallGrid(64));
    gfx::submitOnce(ctx(), [&](VkCommandBuffer cmd) { record(cmd, pass, in); });
    const sh::FogConstants& c = pass.constants;
    const std::vector<float> v = readFogVolume(ctx(), pass, FogVolume::Integrated);
    const float sigmaT = sigmaT3.x;
    float worst = 0.0f;
    for (int k = 0; k < c.grid.z; ++k)
        for (int y = 0; y < c.grid.y; ++y)
            for (int x = 0; x < c.grid.x; ++x) {
                const float t = std::exp(-sigmaT * froxelFarDistance(c, x, y, k));
                const vec3 s = w.fog.scattering / sigmaT *
                               incidentRadiance(c, froxelDirection(c, x, y)) * (1.0f - t);
                const float* got = &v[4 * texel(c, x, y, k)];
                worst = std::max(worst, relativeError(got[3], t));
                for (int ch = 0; ch < 3; ++ch)
                    worst = std::max(worst, relativeError(got[ch], s[ch], 1e-4f));
            }
    EXPECT_LT(worst, 0.01f);
    destroy(ctx(), pass);
}

TEST_F(Fog, HistoryIsDroppedAcrossAJumpInTime) {
    // Two unrelated frames (another hour: another medium) must not blend: after a jump in time
    // the second frame is the closed form of its own medium, as if it were the first.
    FogSettings s = smallGrid(32);
    s.temporal = true;
    FogPass pass = createFogPass(ctx(), s);
    FogInputs first = homogeneousInputs();
    first.fog.scattering *= 4.0f;
    first.time = 100.0;
    gfx::submitOnce(ctx(), [&](VkCommandBuffer cmd) { record(cmd, pass, first); });
    EXPECT_TRUE(pass.historyValid);
    FogInputs second = homogeneousInputs();
    second.time = 100.0 + 3600.0;
    gfx::submitOnce(ctx(), [&](VkCommandBuffer cmd) { record(cmd, pass, second); });
    EXPECT_LT(pass.constants.prevCamera.w, 0.5f) << "the second frame used the history";
    const sh::FogConstants& c = pass.constants;
    const std::vector<float> v = readFogVolume(ctx(), pass, FogVolume::Integrated);
    const float sigmaT = second.fog.extinction().x;
    float worst = 0.0f;
    for (int k = 0; k < c.grid.z; ++k)
        for (int y = 0; y < c.grid.y; ++y)
            for (int x = 0; x < c.grid.x; ++x) {
                const float t = std::exp(-sigmaT * froxelFarDistance(c, x, y, k));
                const vec3 sc = second.fog.scattering / sigmaT *
                                incidentRadiance(c, froxelDirection(c, x, y)) * (1.0f - t);
                const float* got = &v[4 * texel(c, x, y, k)];
                worst = std::max(worst, relativeError(got[3], t));
                for (int ch = 0; ch < 3; ++ch)
                    worst = std::max(worst, relativeError(got[ch], sc[ch], 1e-4f));
            }
    EXPECT_LT(worst, 0.01f);
    // Consecutive frames (1/30 s apart) keep it.
    second.time += 1.0 / 30.0;
    gfx::submitOnce(ctx(), [&](VkCommandBuffer cmd) { record(cmd, pass, second); });
    EXPECT_GT(pass.constants.prevCamera.w, 0.5f);
    destroy(ctx(), pass);
}

TEST_F(Fog, HomogeneousResultDoesNotDependOnSliceCount) {
    const FogInputs in = homogeneousInputs();
    FogPass coarse = createFogPass(ctx(), smallGrid(64));
    FogPass fine = createFogPass(ctx(), smallGrid(128));
    gfx::submitOnce(ctx(), [&](VkCommandBuffer cmd) {
        record(cmd, coarse, in);
        record(cmd, fine, in);
    });
    const std::vector<float> a = readFogVolume(ctx(), coarse, FogVolume::Integrated);
    const std::vector<float> b = readFogVolume(ctx(), fine, FogVolume::Integrated);
    const sh::FogConstants& ca = coarse.constants;
    const sh::FogConstants& cb = fine.constants;
    float worst = 0.0f;
    for (int k = 0; k < ca.grid.z; ++k)
        for (int y = 0; y < ca.grid.y; ++y)
            for (int x = 0; x < ca.grid.x; ++x) {
                // Boundary k + 1 of 64 slices is boundary 2k + 2 of 128.
                const float* pa = &a[4 * texel(ca, x, y, k)];
                const float* pb = &b[4 * texel(cb, x, y, 2 * k + 1)];
                for (int ch = 0; ch < 4; ++ch)
                    worst = std::max(worst, relativeError(pa[ch], pb[ch], 1e-4f));
            }
    EXPECT_LT(worst, 0.005f);
    destroy(ctx(), coarse);
    destroy(ctx(), fine);
}

TEST_F(Fog, DensityFollowsHeightNoiseWindAndBoxes) {
    FogSettings s = smallGrid(32);
    s.boxes.push_back({Aabb{vec3(-6.0f, 20.0f, -2.0f), vec3(6.0f, 40.0f, 6.0f)}, 3.0f, 2.0f});
    FogPass pass = createFogPass(ctx(), s);
    FogInputs in = homogeneousInputs();
    in.fog.heightFalloff = 0.08f;
    in.fog.noise = 0.5f;
    in.fog.noiseScale = 6.0f;
    in.fog.wind = vec3(3.0f, -1.0f, 0.2f);
    in.time = 7.5;
    gfx::submitOnce(ctx(), [&](VkCommandBuffer cmd) { record(cmd, pass, in); });
    const sh::FogConstants& c = pass.constants;
    const std::vector<float> d = readFogVolume(ctx(), pass, FogVolume::Density);
    float worst = 0.0f;
    int inBox = 0;
    double sumDiffStill = 0.0;
    for (int k = 0; k < c.grid.z; ++k)
        for (int y = 0; y < c.grid.y; ++y)
            for (int x = 0; x < c.grid.x; ++x) {
                const vec3 p = froxelPoint(c, x, y, k);
                float expected = sh::fogDensity(p, 0.08f, 0.5f, 1.0f / 6.0f, in.fog.wind * 7.5f);
                const FogBoxSettings& b = s.boxes[0];
                const float box = sh::fogBoxDensity(p, b.bounds.min, b.bounds.max, 3.0f, 2.0f);
                inBox += box > 2.9f ? 1 : 0;
                expected += box;
                const float got = d[texel(c, x, y, k)];
                worst = std::max(worst, relativeError(got, expected, 0.01f));
                // The same point without the wind's drift has different noise.
                sumDiffStill +=
                    std::abs(got - box - sh::fogDensity(p, 0.08f, 0.5f, 1.0f / 6.0f, vec3(0.0f)));
            }
    EXPECT_LT(worst, 0.003f); // R16F storage
    EXPECT_GT(inBox, 20);
    EXPECT_GT(sumDiffStill / double(d.size()), 0.02);
    destroy(ctx(), pass);
}

TEST_F(Fog, ShadowingBoxCastsAVolumetricShadowWhereTheGeometrySays) {
    // A floating box; the light comes steeply from the south-east, so its shadow is a slanted
    // column under the box.
    World world;
    world.materials = {test::greyMaterial(0.5f, "box")};
    const vec3 lo(-4.0f, 26.0f, 8.0f), hi(4.0f, 34.0f, 14.0f);
    world.meshes.push_back(test::boxMesh(lo, hi, 0));
    world.instances.push_back({0, mat4(1.0f)});
    const FlatScene flat = flatten(world);
    SceneGpu scene = createSceneGpu(ctx(), world, flat);
    ShadowPass shadows = createShadowPass(ctx(), 512);

    FogInputs in = homogeneousInputs();
    in.camera.position = vec3(0.0f, 0.0f, 3.0f);
    in.camera.target = vec3(0.0f, 30.0f, 3.0f);
    in.sky = {}; // main light only: shadowed froxels scatter nothing
    in.lightDirection = glm::normalize(vec3(0.4f, -0.2f, 1.0f));
    const Cascades cascades =
        fitCascades(in.camera, in.aspect, in.lightDirection, scene.bounds, CascadeSettings{});
    in.shadows = &shadows;
    in.cascades = &cascades;
    FogPass pass = createFogPass(ctx(), smallGrid(64));
    gfx::submitOnce(ctx(), [&](VkCommandBuffer cmd) {
        record(cmd, shadows, scene, cascades);
        record(cmd, pass, in);
    });
    const sh::FogConstants& c = pass.constants;
    const std::vector<float> v = readFogVolume(ctx(), pass, FogVolume::Lighting);

    // Does the ray from p towards the light hit the box grown by `margin` (slab test)?
    auto hits = [&](vec3 p, float margin) {
        const vec3 l = in.lightDirection;
        float t0 = 0.0f, t1 = 1e9f;
        for (int a = 0; a < 3; ++a) {
            const float lo_ = lo[a] - margin, hi_ = hi[a] + margin;
            if (std::abs(l[a]) < 1e-6f) {
                if (p[a] < lo_ || p[a] > hi_) return false;
                continue;
            }
            float ta = (lo_ - p[a]) / l[a], tb = (hi_ - p[a]) / l[a];
            if (ta > tb) std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
        }
        return t0 <= t1;
    };
    auto inside = [&](vec3 p, float margin) {
        return glm::all(glm::greaterThan(p, lo - margin)) &&
               glm::all(glm::lessThan(p, hi + margin));
    };
    int shadowed = 0, lit = 0;
    double shadowedSum = 0.0, litSum = 0.0;
    float worstLit = 0.0f;
    for (int k = 0; k < c.grid.z; ++k)
        for (int y = 0; y < c.grid.y; ++y)
            for (int x = 0; x < c.grid.x; ++x) {
                const vec3 p = froxelPoint(c, x, y, k);
                if (p.y < 15.0f || p.y > 45.0f || inside(p, 1.0f)) continue;
                const vec3 dir = froxelDirection(c, x, y);
                const float expected = in.fog.scattering.y *
                                       sh::fogPhaseHG(glm::dot(in.lightDirection, dir), 0.5f) *
                                       in.lightIrradiance.y;
                const float got = v[4 * texel(c, x, y, k) + 1];
                if (hits(p, -1.0f)) { // well inside the shadow
                    ++shadowed;
                    shadowedSum += got / expected;
                } else if (!hits(p, 1.0f)) { // well clear of it
                    ++lit;
                    litSum += got / expected;
                    worstLit = std::max(worstLit, relativeError(got, expected));
                }
            }
    ASSERT_GT(shadowed, 30);
    ASSERT_GT(lit, 100);
    EXPECT_LT(shadowedSum / shadowed, 0.02) << "in-scattering inside the box's shadow";
    EXPECT_NEAR(litSum / lit, 1.0, 0.01) << "in-scattering beside it";
    EXPECT_LT(worstLit, 0.02f);
    destroy(ctx(), pass);
    destroy(ctx(), shadows);
    destroy(ctx(), scene);
}

TEST_F(Fog, PointAndSpotLightsLightTheirFroxels) {
    FogInputs in = homogeneousInputs();
    in.lightIrradiance = vec3(0.0f);
    in.sky = {};
    std::vector<Light> lights(3);
    lights[0].type = Light::Type::Point;
    lights[0].position = vec3(3.0f, 20.0f, 3.0f);
    lights[0].color = vec3(1.0f, 0.8f, 0.6f);
    lights[0].intensity = 100.0f;
    lights[0].range = 15.0f;
    lights[0].nightOnly = true;
    lights[1].type = Light::Type::Spot;
    lights[1].position = vec3(-4.0f, 35.0f, 8.0f);
    lights[1].direction = vec3(0.0f, 0.0f, -1.0f);
    lights[1].color = vec3(0.6f, 0.8f, 1.0f);
    lights[1].intensity = 400.0f;
    lights[1].range = 20.0f;
    lights[1].innerConeAngle = 0.3f;
    lights[1].outerConeAngle = 0.6f;
    lights[1].nightOnly = false;
    lights[2] = lights[0];
    lights[2].position = vec3(-6.0f, 12.0f, 1.0f);
    in.lights = lights;
    FogSettings s = smallGrid(64);
    s.punctualScale = 0.05f; // bright enough that most froxels hold normal half floats
    FogPass pass = createFogPass(ctx(), s);

    for (float night : {1.0f, 0.0f}) {
        in.nightLights = night;
        gfx::submitOnce(ctx(), [&](VkCommandBuffer cmd) { record(cmd, pass, in); });
        const sh::FogConstants& c = pass.constants;
        EXPECT_EQ(pass.lightCount, night > 0.0f ? 3u : 1u);
        const std::vector<float> v = readFogVolume(ctx(), pass, FogVolume::Lighting);
        float worst = 0.0f;
        double total = 0.0;
        for (int k = 0; k < c.grid.z; ++k)
            for (int y = 0; y < c.grid.y; ++y)
                for (int x = 0; x < c.grid.x; ++x) {
                    const vec3 p = froxelPoint(c, x, y, k);
                    const vec3 dir = froxelDirection(c, x, y);
                    vec3 radiance(0.0f);
                    for (const Light& l : lights) {
                        if (l.nightOnly && night == 0.0f) continue;
                        const float cosOuter = std::cos(l.outerConeAngle);
                        const sh::FogLight g{vec4(l.position, l.range),
                                             vec4(l.color * l.intensity * s.punctualScale,
                                                  l.type == Light::Type::Spot ? 1.0f : 0.0f),
                                             vec4(glm::normalize(l.direction), cosOuter),
                                             vec4(std::cos(l.innerConeAngle), 0.0f, 0.0f, 0.0f)};
                        const vec3 e = sh::fogPunctualIrradiance(p, g.positionRange, g.intensity,
                                                                 g.spotDirection, g.spotParams);
                        const vec3 toLight = glm::normalize(l.position - p);
                        radiance += sh::fogPhaseHG(glm::dot(toLight, dir), 0.5f) * e;
                    }
                    const vec3 expected = in.fog.scattering * radiance;
                    const float* got = &v[4 * texel(c, x, y, k)];
                    for (int ch = 0; ch < 3; ++ch) {
                        worst = std::max(worst, std::abs(got[ch] - expected[ch]) /
                                                    std::max(expected[ch], 1e-5f));
                        total += got[ch];
                    }
                }
        EXPECT_LT(worst, 0.01f) << "night " << night;
        EXPECT_GT(total, 0.0);
    }
    destroy(ctx(), pass);
}

TEST_F(Fog, TemporalReprojectionKeepsAStaticHomogeneousMediumExact) {
    // With the history on, a static camera blends frames sampled at different jittered depths;
    // in a homogeneous medium every sample has the same value, so the result stays the closed
    // form (a wrong reprojection or history layout would show as a difference).
    FogSettings s = smallGrid(64);
    s.temporal = true;
    FogPass pass = createFogPass(ctx(), s);
    const FogInputs in = homogeneousInputs();
    for (int frame = 0; frame < 3; ++frame)
        gfx::submitOnce(ctx(), [&](VkCommandBuffer cmd) { record(cmd, pass, in); });
    EXPECT_TRUE(pass.historyValid);
    EXPECT_GT(pass.constants.prevCamera.w, 0.5f);
    const sh::FogConstants& c = pass.constants;
    const std::vector<float> v = readFogVolume(ctx(), pass, FogVolume::Integrated);
    const float sigmaT = in.fog.extinction().x;
    float worst = 0.0f;
    for (int k = 0; k < c.grid.z; ++k)
        for (int y = 0; y < c.grid.y; ++y)
            for (int x = 0; x < c.grid.x; ++x) {
                const float d = froxelFarDistance(c, x, y, k);
                const float t = std::exp(-sigmaT * d);
                const vec3 sc = in.fog.scattering / sigmaT *
                                incidentRadiance(c, froxelDirection(c, x, y)) * (1.0f - t);
                const float* got = &v[4 * texel(c, x, y, k)];
                worst = std::max(worst, relativeError(got[3], t));
                for (int ch = 0; ch < 3; ++ch)
                    worst = std::max(worst, relativeError(got[ch], sc[ch], 1e-4f));
            }
    EXPECT_LT(worst, 0.01f);
    destroy(ctx(), pass);
}

TEST_F(Fog, FrameComposeAppliesTheVolumeAtEveryPixel) {
    // The whole frame: a homogeneous medium (fog shadows off, so the in-scattering has its closed
    // form) over a plane and a wall. Compose's fog texel (the fog layers) is the closed form at
    // the pixel's own distance, for surfaces and for the sky (the fog to the end of the range),
    // and the combined image is exactly the unfogged one through fogApply with that texel.
    const World world = test::planeAndWall(0.8f, 0.6f);
    const FlatScene flat = flatten(world);
    const probes::Bake b = test::syntheticBake(
        vec2(-64.0f, -64.0f), ivec2(4, 4), 16, 2.0f,
        [](ivec2, uint32_t) { return probes::ProbeIrradiance{}; },
        [](ivec2) {
            probes::ProbeInfo info;
            info.state = probes::ProbeState::Baked;
            info.z = 1.5f;
            return info;
        });
    FrameSettings settings;
    settings.cascades.mapSize = 512;
    settings.fog.shadows = false;
    FrameRenderer renderer = test::frameRenderer(ctx(), world, flat, 16, b.timeCount(), settings);
    Camera cam;
    cam.position = vec3(-20.0f, -40.0f, 6.0f);
    cam.target = vec3(0.0f, 0.0f, 4.0f); // the horizon is in view: sky pixels too
    const SlotTags tags = test::residentWindow(renderer.atlas(), b, cam.position);
    const FogInputs medium = homogeneousInputs();
    FrameLighting lighting;
    lighting.lightDirection = medium.lightDirection;
    lighting.lightIrradiance = medium.lightIrradiance;
    lighting.sky = medium.sky;
    lighting.fog = medium.fog;
    const shared::ProbeGiConstants constants =
        makeProbeGiConstants(ProbeGiSettings{}, b.settings, b.grid, tags,
                             shared::TimeBlend{4, 4, 0.0f}, cam.position, lighting.lightIrradiance);
    test::renderFrames(renderer, cam, {160, 96}, lighting, constants);

    const sh::FogConstants& c = renderer.fog().constants;
    const ImageF fog = renderer.readLayer(Layer::Fog);
    const ImageF combined = renderer.readLayer(Layer::Combined);
    const ImageF lit = renderer.readLayer(Layer::CombinedSsao);
    const ImageF ssr = renderer.readLayer(Layer::Ssr);
    const ImageF position = renderer.readLayer(Layer::Position);
    const float sigmaT = medium.fog.extinction().x;
    float worstT = 0.0f, worstS = 0.0f, worstApply = 0.0f;
    int surfaces = 0, skies = 0;
    for (uint32_t y = 0; y < fog.height; ++y)
        for (uint32_t x = 0; x < fog.width; ++x) {
            const vec2 uv((float(x) + 0.5f) / float(fog.width),
                          (float(y) + 0.5f) / float(fog.height));
            // Outside the outermost froxel centres the volume is clamped, not extrapolated.
            if (uv.x < 0.5f / float(c.grid.x) || uv.x > 1.0f - 0.5f / float(c.grid.x) ||
                uv.y < 0.5f / float(c.grid.y) || uv.y > 1.0f - 0.5f / float(c.grid.y))
                continue;
            const float* pos = position.pixel(x, y);
            const vec3 dir = sh::fogRayDirection(c.invViewProj, vec3(c.camera), uv);
            const bool sky = pos[3] <= 0.0f;
            const float d = sky ? c.camera.w / glm::dot(dir, vec3(c.forward)) : pos[3];
            if (!sky && d > 0.95f * c.camera.w) continue; // beyond the volume's range
            (sky ? skies : surfaces) += 1;
            const float t = std::exp(-sigmaT * d);
            const vec3 sc = medium.fog.scattering / sigmaT * incidentRadiance(c, dir) * (1.0f - t);
            const float* f = fog.pixel(x, y);
            worstT = std::max(worstT, relativeError(f[3], t));
            for (int ch = 0; ch < 3; ++ch)
                worstS = std::max(worstS, relativeError(f[ch], sc[ch], 1e-3f));
            // combined = fogApply(mix(lit, ssr, reflectance), texel) (no rain).
            const float* l = lit.pixel(x, y);
            const float* r = ssr.pixel(x, y);
            const float* got = combined.pixel(x, y);
            for (int ch = 0; ch < 3; ++ch) {
                const float unfogged = sky ? l[ch] : l[ch] + (r[ch] - l[ch]) * r[3];
                const float want = unfogged * f[3] + f[ch];
                worstApply = std::max(worstApply, relativeError(got[ch], want, 1e-2f));
            }
        }
    EXPECT_GT(surfaces, 5000);
    EXPECT_GT(skies, 500);
    EXPECT_LT(worstT, 0.01f) << "transmittance layer";
    EXPECT_LT(worstS, 0.01f) << "in-scattering layer";
    EXPECT_LT(worstApply, 0.005f) << "combined = fogApply(unfogged, fog texel)";
}
