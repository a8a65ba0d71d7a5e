// The physically based sky (docs/sky.md) against a brute-force CPU reference of the same
// atmosphere (render/atmosphere_reference.h) and closed forms: the transmittance LUT against the
// closed-form optical depth of vertical rays (and the reference integral elsewhere) within 0.5 %;
// the sky-view LUT against the reference's ray march at >= 200 directions for sun elevations
// -4, 2, 10, 30, 60 and 90 degrees within 3 %; the ambient cube against the reference's
// hemisphere integral within 3 %; and physical sanity (a bluer zenith than horizon at noon, a red
// setting sun).
#include "core/colour.h"
#include "core/sun.h"
#include "core/weather.h"
#include "render/atmosphere.h"
#include "render/atmosphere_reference.h"
#include "render/camera.h"
#include "render/frame_lighting.h"
#include "render/sky_light.h"
#include "render/sky_pass.h"
#include "shaders/shared/atmosphere.h"
#include "support/cli.h"

#include "gfx/testing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace meridian;
using namespace meridian::render;
namespace sh = meridian::shared;

namespace {

class Sky : public gfx::testing::GpuTest {};

// Destroys the pass however the test ends (an ASSERT returns early).
struct PassGuard {
    gfx::Context& ctx;
    SkyPass& pass;
    ~PassGuard() { destroy(ctx, pass); }
};

constexpr float kTestPi = 3.14159265358979323846f;

vec3 sunAtElevation(float deg) {
    const float e = deg * kTestPi / 180.0f;
    // Azimuth 30 degrees east of south-east: any azimuth, the sky turns with it.
    const float az = 2.2f;
    return vec3(std::cos(e) * std::sin(az), std::cos(e) * std::cos(az), std::sin(e));
}

float relErr(float got, float want, float floor) {
    return std::abs(got - want) / std::max(std::abs(want), floor);
}

vec3 texel(const std::vector<float>& v, int w, int x, int y) {
    const size_t i = (size_t(y) * size_t(w) + size_t(x)) * 4;
    return vec3(v[i], v[i + 1], v[i + 2]);
}

SkyInputs inputsFor(vec3 sun, float cameraZ = 20.0f) {
    SkyInputs in;
    in.sunDirection = sun;
    in.sunIrradiance = vec3(kSunIrradianceTop);
    in.nightDirection = vec3(0.0f, 0.0f, 1.0f);
    in.camera = vec3(0.0f, 0.0f, cameraZ);
    return in;
}

} // namespace

TEST(SkyMath, PhaseFunctionsIntegrateToOne) {
    double r = 0.0, m = 0.0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
        const float c = -1.0f + 2.0f * (float(i) + 0.5f) / float(n);
        r += sh::atmospherePhaseRayleigh(c) * 2.0 * kTestPi * (2.0 / n);
        m += sh::atmospherePhaseMie(c, 0.8f) * 2.0 * kTestPi * (2.0 / n);
    }
    EXPECT_NEAR(r, 1.0, 1e-4);
    EXPECT_NEAR(m, 1.0, 2e-3);
}

TEST(SkyMath, LutParameterizationsInvert) {
    const sh::AtmosphereConstants a = makeAtmosphereConstants({}, vec3(0, 0, 1), vec3(0.0f));
    for (float xr : {0.0f, 0.3f, 1.0f})
        for (float xm : {0.0f, 0.25f, 0.5f, 0.9f, 1.0f}) {
            const vec2 rmu = sh::atmosphereTransmittanceRMu(a, xm, xr);
            const vec2 uv = sh::atmosphereTransmittanceUv(a, rmu.x, rmu.y);
            EXPECT_NEAR(sh::atmosphereUnitFromUv(uv.x, float(sh::kTransmittanceLutWidth)), xm, 2e-3)
                << xr << " " << xm;
            EXPECT_NEAR(sh::atmosphereUnitFromUv(uv.y, float(sh::kTransmittanceLutHeight)), xr,
                        1e-4);
        }
    const float r = a.radii.x + 0.02f;
    for (float u : {0.0f, 0.3f, 1.0f})
        for (float v : {0.05f, 0.3f, 0.49f, 0.6f, 0.95f}) {
            const vec2 ang = sh::atmosphereSkyViewDirection(a, r, u, v);
            const vec2 uv = sh::atmosphereSkyViewUv(a, r, ang.x, ang.y);
            EXPECT_NEAR(sh::atmosphereUnitFromUv(uv.x, float(sh::kSkyViewLutWidth)), u, 1e-3);
            EXPECT_NEAR(sh::atmosphereUnitFromUv(uv.y, float(sh::kSkyViewLutHeight)), v, 1e-3);
        }
}

// The reference's own integral against the closed form: the reference is trustworthy.
TEST(SkyMath, ReferenceTransmittanceMatchesClosedFormVertically) {
    const sh::AtmosphereConstants a = makeAtmosphereConstants({}, vec3(0, 0, 1), vec3(0.0f));
    const AtmosphereReference ref(a);
    for (float h : {0.0f, 1.0f, 8.0f, 30.0f, 80.0f}) {
        const float top = a.radii.y - a.radii.x;
        const vec3 tau =
            vec3(a.rayleighScatter) * sh::atmosphereExpDepthVertical(h, top, a.rayleighScatter.w) +
            vec3(a.mieExtinction) * sh::atmosphereExpDepthVertical(h, top, a.mieScatter.w) +
            vec3(a.ozoneAbsorption) *
                sh::atmosphereOzoneDepthVertical(h, top, a.mieExtinction.w, a.ozoneAbsorption.w);
        const vec3 want = glm::exp(-tau);
        const vec3 got = ref.transmittance(a.radii.x + h, 1.0f);
        for (int c = 0; c < 3; ++c) EXPECT_LT(relErr(got[c], want[c], 1e-6f), 1e-4f) << h;
    }
}

TEST_F(Sky, TransmittanceLutMatchesTheClosedFormOpticalDepth) {
    SkyPass pass = createSkyPass(ctx());
    PassGuard guard{ctx(), pass};
    const SkyInputs in = inputsFor(sunAtElevation(45.0f));
    ASSERT_TRUE(update(ctx(), pass, in));
    const std::vector<float> lut = readSkyLut(ctx(), pass, SkyLut::Transmittance);
    const sh::AtmosphereConstants& a = pass.constants[0];
    const AtmosphereReference ref(a);
    const int W = sh::kTransmittanceLutWidth, H = sh::kTransmittanceLutHeight;
    float worstVertical = 0.0f, worstSlant = 0.0f;
    for (int y = 0; y < H; ++y) {
        // Column 0 is straight up (x_mu = 0): the closed form of each profile's integral.
        const vec2 rmu = sh::atmosphereTransmittanceRMu(a, 0.0f, float(y) / float(H - 1));
        ASSERT_NEAR(rmu.y, 1.0f, 1e-4f); // float rounding at the top row
        const float h = rmu.x - a.radii.x, top = a.radii.y - a.radii.x;
        const vec3 tau =
            vec3(a.rayleighScatter) * sh::atmosphereExpDepthVertical(h, top, a.rayleighScatter.w) +
            vec3(a.mieExtinction) * sh::atmosphereExpDepthVertical(h, top, a.mieScatter.w) +
            vec3(a.ozoneAbsorption) *
                sh::atmosphereOzoneDepthVertical(h, top, a.mieExtinction.w, a.ozoneAbsorption.w);
        const vec3 want = glm::exp(-tau), got = texel(lut, W, 0, y);
        for (int c = 0; c < 3; ++c)
            worstVertical = std::max(worstVertical, relErr(got[c], want[c], 1e-6f));
        // Slant rays (no closed form on a sphere): the reference's 4096-step integral.
        for (int x = 7; x < W; x += 16) {
            const vec2 q =
                sh::atmosphereTransmittanceRMu(a, float(x) / float(W - 1), float(y) / float(H - 1));
            const vec3 w2 = ref.transmittance(q.x, q.y), g2 = texel(lut, W, x, y);
            for (int c = 0; c < 3; ++c)
                if (w2[c] > 1e-6f) worstSlant = std::max(worstSlant, relErr(g2[c], w2[c], 1e-6f));
        }
    }
    std::printf("transmittance LUT: worst relative error %.5f %% vertical (closed form), %.5f %% "
                "slant (reference)\n",
                100.0 * worstVertical, 100.0 * worstSlant);
    EXPECT_LT(worstVertical, 0.005f);
    EXPECT_LT(worstSlant, 0.005f);
}

TEST_F(Sky, SkyRadianceMatchesTheReferenceAtSixSunElevations) {
    SkyPass pass = createSkyPass(ctx());
    PassGuard guard{ctx(), pass};
    const int W = sh::kSkyViewLutWidth, H = sh::kSkyViewLutHeight;
    std::unique_ptr<AtmosphereReference> ref;
    for (float elevation : {-4.0f, 2.0f, 10.0f, 30.0f, 60.0f, 90.0f}) {
        const SkyInputs in = inputsFor(sunAtElevation(elevation));
        ASSERT_TRUE(update(ctx(), pass, in, true));
        const sh::AtmosphereConstants& a = pass.constants[0];
        if (!ref) ref = std::make_unique<AtmosphereReference>(a); // the sun does not enter it
        const std::vector<float> lut = readSkyLut(ctx(), pass, SkyLut::SkyViewSun);
        const float r = a.radii.x + a.camera.w;
        const vec3 sun = sh::atmosphereLocalSun(a.sunDirection.z);
        // The sky's brightest texel sets the floor of the relative error: a texel darker than
        // 1e-3 of it (deep in the Earth's shadow at -4 degrees) is compared to that floor.
        float peak = 0.0f;
        for (int y = 0; y < H / 2; ++y)
            for (int x = 0; x < W; ++x) peak = std::max(peak, texel(lut, W, x, y).y);
        int count = 0, worstX = 0, worstY = 0;
        float worst = 0.0f;
        vec3 worstGot(0.0f), worstWant(0.0f);
        // The upper half (the sky itself): 24 azimuths x 14 zenith angles = 336 directions.
        for (int y = 1; y < H / 2; y += 4)
            for (int x = 3; x < W; x += 8) {
                const vec2 ang = sh::atmosphereSkyViewDirection(a, r, float(x) / float(W - 1),
                                                                float(y) / float(H - 1));
                const vec3 d = sh::atmosphereLocalDirection(ang.x, ang.y);
                const vec3 want = ref->skyRadiance(r, d, sun);
                const vec3 got = texel(lut, W, x, y);
                for (int c = 0; c < 3; ++c)
                    if (relErr(got[c], want[c], 1e-3f * peak) > worst) {
                        worst = relErr(got[c], want[c], 1e-3f * peak);
                        worstX = x;
                        worstY = y;
                        worstGot = got;
                        worstWant = want;
                    }
                ++count;
            }
        std::printf("sun %5.1f deg: sky view vs reference at %d directions, worst %.3f %% at "
                    "texel (%d, %d): GPU %.3g %.3g %.3g reference %.3g %.3g %.3g (peak %.3g)\n",
                    elevation, count, 100.0 * worst, worstX, worstY, worstGot.x, worstGot.y,
                    worstGot.z, worstWant.x, worstWant.y, worstWant.z, peak);
        EXPECT_GE(count, 200);
        EXPECT_LT(worst, 0.03f) << "sun elevation " << elevation;
    }
}

TEST_F(Sky, AmbientCubeMatchesTheBruteForceIntegral) {
    SkyPass pass = createSkyPass(ctx());
    PassGuard guard{ctx(), pass};
    std::unique_ptr<AtmosphereReference> ref;
    for (float elevation : {5.0f, 35.0f}) {
        const vec3 sunWorld = sunAtElevation(elevation);
        ASSERT_TRUE(update(ctx(), pass, inputsFor(sunWorld), true));
        const sh::AtmosphereConstants& a = pass.constants[0];
        if (!ref) ref = std::make_unique<AtmosphereReference>(a);
        const std::array<vec3, 6> want = ref->ambientCube(a.radii.x + a.camera.w, sunWorld);
        float top = 0.0f;
        for (const vec3& f : want) top = std::max(top, f.y);
        for (size_t f = 0; f < 6; ++f) {
            const vec3 got = pass.cubes[0][f] / kSunIrradianceTop;
            for (int c = 0; c < 3; ++c) {
                std::printf("sun %4.1f deg face %zu ch %d: GPU %.5f reference %.5f\n", elevation, f,
                            c, got[c], want[f][c]);
                // The -Z face sees no sky (0 both); the floor keeps it from dividing by 0.
                EXPECT_LT(relErr(got[c], want[f][c], 1e-3f * top), 0.03f)
                    << "face " << f << " channel " << c << " sun " << elevation;
            }
        }
        EXPECT_GT(want[4].z, 0.0f);
    }
}

TEST_F(Sky, NoonZenithIsBluerThanTheHorizonAndTheLowSunIsRed) {
    SkyPass pass = createSkyPass(ctx());
    PassGuard guard{ctx(), pass};
    ASSERT_TRUE(update(ctx(), pass, inputsFor(sunAtElevation(75.0f))));
    const std::vector<float> lut = readSkyLut(ctx(), pass, SkyLut::SkyViewSun);
    const int W = sh::kSkyViewLutWidth, H = sh::kSkyViewLutHeight;
    // Row 0 is the zenith, the last row of the upper half the horizon; away from the sun.
    const vec3 zenith = texel(lut, W, W - 1, 0);
    const vec3 horizon = texel(lut, W, W - 1, H / 2 - 1);
    std::printf("noon sky: zenith b/r %.3f, horizon b/r %.3f\n", zenith.z / zenith.x,
                horizon.z / horizon.x);
    EXPECT_GT(zenith.z / zenith.x, horizon.z / horizon.x);
    EXPECT_GT(zenith.z, zenith.x);
    // The sun's transmitted colour at 2 degrees: from the LUT and from the CPU integral.
    const sh::AtmosphereConstants& a = pass.constants[0];
    const vec3 t2 = atmosphereTransmittanceTowards(a, 0.0f, sunAtElevation(2.0f));
    std::printf("sun at 2 deg: transmittance %.4f %.4f %.4f (R/B %.1f)\n", t2.x, t2.y, t2.z,
                t2.x / t2.z);
    EXPECT_GT(t2.x / t2.z, 3.0f);
    const vec3 t90 = atmosphereTransmittanceTowards(a, 0.0f, vec3(0, 0, 1));
    EXPECT_GT(t90.z, 0.7f); // a clear zenith sun is white-ish
    EXPECT_LT(t90.x / t90.z, 1.4f);
}

TEST_F(Sky, LutsUpdateOnlyWhenTheSunMovesBeyondTheSetAngleAndKeepTheAtmospheresTables) {
    SkyPass pass = createSkyPass(ctx(), SkySettings{.updateAngleDeg = 0.5f});
    PassGuard guard{ctx(), pass};
    ASSERT_TRUE(update(ctx(), pass, inputsFor(sunAtElevation(30.0f))));
    EXPECT_FALSE(update(ctx(), pass, inputsFor(sunAtElevation(30.3f))));
    // A night light that does not shine (the moon down) moving does not count.
    SkyInputs moonDown = inputsFor(sunAtElevation(30.3f));
    moonDown.nightDirection = glm::normalize(vec3(1.0f, 0.0f, 0.2f));
    EXPECT_FALSE(update(ctx(), pass, moonDown));
    EXPECT_TRUE(update(ctx(), pass, inputsFor(sunAtElevation(30.8f))));
    // A moving sun keeps the transmittance and multiple-scattering LUTs (they depend on the
    // atmosphere only) and recomputes the sky view and the cubes, which equal a fresh pass's.
    auto timed = [&](const char* name) {
        for (const auto& [n, ms] : pass.timings)
            if (n == name) return true;
        return false;
    };
    EXPECT_FALSE(timed("sky multiscatter"));
    EXPECT_FALSE(timed("sky transmittance"));
    EXPECT_TRUE(timed("sky view"));
    {
        SkyPass fresh = createSkyPass(ctx());
        PassGuard freshGuard{ctx(), fresh};
        ASSERT_TRUE(update(ctx(), fresh, inputsFor(sunAtElevation(30.8f))));
        for (size_t f = 0; f < 6; ++f)
            EXPECT_LE(glm::length(fresh.cubes[0][f] - pass.cubes[0][f]),
                      1e-6f * glm::length(fresh.cubes[0][f]) + 1e-9f)
                << "face " << f;
    }
    SkyInputs hazy = inputsFor(sunAtElevation(30.8f));
    hazy.atmosphere.turbidity = 3.0f;
    EXPECT_TRUE(update(ctx(), pass, hazy));
    EXPECT_TRUE(timed("sky multiscatter")); // another atmosphere: every LUT again
    EXPECT_EQ(pass.updates, 3u);
    ASSERT_FALSE(pass.timings.empty());
    for (const auto& [name, ms] : pass.timings) {
        std::printf("%s: %.2f ms GPU\n", name.c_str(), ms);
        EXPECT_GE(ms, 0.0);
    }
}

// The aerial-perspective volume (Hillaire 2020, section 5.4; docs/sky.md "Aerial perspective")
// against the reference's march of the same froxels (airSegment: 512 steps against the GPU's 4
// a slice, its own fine transmittance and multiple-scattering tables): 180 froxels of 5 slices
// from 1 to 32 km beyond a 100 m start, the sun at 10 degrees, in-scattering within 3 % and the
// mean transmittance within 0.5 %.
TEST_F(Sky, AerialPerspectiveVolumeMatchesTheReference) {
    SkyPass pass = createSkyPass(ctx());
    PassGuard guard{ctx(), pass};
    const vec3 sun = sunAtElevation(10.0f);
    ASSERT_TRUE(update(ctx(), pass, inputsFor(sun)));
    // Looking 30 degrees up, across the sun's azimuth: every column above the horizon.
    Camera cam;
    cam.position = vec3(0.0f, 0.0f, 20.0f);
    cam.target = cam.position + vec3(0.6f, 0.6f, 0.49f);
    const mat4 inv = glm::inverse(cam.projection(1.0f) * cam.view());
    const float start = 100.0f;
    setAerialView(pass, AerialView{inv, cam.position, cam.forward(), start});
    gfx::submitOnce(ctx(), [&](VkCommandBuffer cmd) {
        gfx::timerReset(cmd, pass.timer);
        recordAerial(cmd, pass, &pass.timer);
    });
    for (const auto& [name, ms] : gfx::timerResults(ctx(), pass.timer))
        std::printf("%s: %.2f ms GPU\n", name.c_str(), ms);
    const std::vector<float> v = readSkyLut(ctx(), pass, SkyLut::Aerial);
    const int n = sh::kAerialLutSize;
    ASSERT_EQ(v.size(), size_t(n) * size_t(n) * size_t(n) * 4);
    const AtmosphereReference ref(pass.constants[0]);
    const float r = pass.constants[0].radii.x + pass.constants[0].camera.w;
    const float sliceM = pass.constants[0].aerial.x * 1000.0f / float(n);
    float worstL = 0.0f, worstT = 0.0f, peak = 0.0f;
    int checked = 0;
    for (int k : {0, 2, 7, 15, 31}) {
        for (int y = 1; y < n; y += 6)
            for (int x = 1; x < n; x += 6) {
                const vec2 ndc = (vec2(float(x), float(y)) + 0.5f) / float(n) * 2.0f - 1.0f;
                const vec4 far = inv * vec4(ndc, 1.0f, 1.0f);
                const vec3 d = glm::normalize(vec3(far) / far.w - cam.position);
                ASSERT_GT(d.z, 0.0f);
                const float perDepth = 0.001f / glm::dot(d, cam.forward());
                const auto seg = ref.airSegment(r, d, sun, start * perDepth,
                                                (start + float(k + 1) * sliceM) * perDepth);
                const vec3 want = seg.radiance * kSunIrradianceTop;
                const float* got = &v[((size_t(k) * size_t(n) + size_t(y)) * size_t(n) + x) * 4];
                peak = std::max(peak, want.z);
                for (int c = 0; c < 3; ++c)
                    worstL = std::max(worstL, relErr(got[c], want[c], 1e-3f * peak));
                const vec3 t = seg.transmittance;
                worstT = std::max(worstT, relErr(got[3], (t.x + t.y + t.z) / 3.0f, 1e-3f));
                ++checked;
            }
    }
    std::printf("aerial perspective: %d froxels, worst in-scattering %.4f, transmittance %.4f\n",
                checked, worstL, worstT);
    EXPECT_EQ(checked, 180);
    EXPECT_GT(peak, 0.0f);
    EXPECT_LT(worstL, 0.03f);
    EXPECT_LT(worstT, 0.005f);
}

// Oslo on 21 December 2026 (UTC+1): the northern winter city of the sky's checks.
static GeoLocation osloWinterSolstice() {
    return {.latitudeDeg = 59.91,
            .longitudeDeg = 10.75,
            .year = 2026,
            .month = 12,
            .day = 21,
            .timezoneHours = 1.0};
}

// The case: Oslo on 21 December at 08:00, the sun 8 degrees below the horizon. The main
// light is the night light, at night level, not daylight; the Caribbean noon sun is about 3.
TEST(SkyLight, OsloWinterMorningIsNightAndTropicalNoonIsDay) {
    const GeoLocation oslo = osloWinterSolstice();
    const WeatherPreset clear = loadWeather("clear");
    const FrameLighting morning = frameLighting(oslo, 8.0, evaluate(clear, 8.0, oslo));
    const MainLight ml = mainLight(oslo, 8.0);
    std::printf("Oslo 21 Dec 08:00: sun %.2f deg, main light irradiance %.4f %.4f %.4f\n",
                ml.sun.elevationDeg, morning.lightIrradiance.x, morning.lightIrradiance.y,
                morning.lightIrradiance.z);
    EXPECT_LT(ml.sun.elevationDeg, -6.0);
    EXPECT_TRUE(morning.atmosphere);
    EXPECT_LT(luminance(morning.lightIrradiance), 0.08f);
    EXPECT_LE(luminance(morning.lightIrradiance),
              luminance(kNightLightFloor + kMoonIrradianceTop) + 1e-6f);
    const GeoLocation harbour;
    const FrameLighting noon = frameLighting(harbour, 12.0, evaluate(clear, 12.0, harbour));
    std::printf("harbour 21 Jun 12:00: main light irradiance %.3f %.3f %.3f\n",
                noon.lightIrradiance.x, noon.lightIrradiance.y, noon.lightIrradiance.z);
    EXPECT_GT(luminance(noon.lightIrradiance), 2.6f);
    EXPECT_LT(luminance(noon.lightIrradiance), 3.4f);
    EXPECT_GT(luminance(noon.lightIrradiance), 30.0f * luminance(morning.lightIrradiance));
    // Sunset reddens by the atmosphere: the light at 2 degrees against noon's.
    const PhysicalLight low = physicalMainLight(mainLight(harbour, 18.55), AtmosphereParams{});
    EXPECT_GT(low.sunTransmittance.x / low.sunTransmittance.z,
              3.0f * noon.lightIrradiance.x / noon.lightIrradiance.z);
    // Overcast dims the direct light by the cloud's factor.
    const FrameLighting grey =
        frameLighting(harbour, 12.0, evaluate(loadWeather("overcast"), 12.0, harbour));
    EXPECT_LT(luminance(grey.lightIrradiance), 0.25f * luminance(noon.lightIrradiance));
}

// The report's function (render/sky_light.h): the main light and the ambient cube over a day at
// the harbour in June and in Oslo in December, with the frame's own steps. Checked against the
// solar position (core/sun.h, tested against NREL's tables), physical ordering (a low winter sun
// is dimmer and redder than the tropical noon sun, overcast greys the sky) and the sky pass's
// cube (no clouds: the clear cube plus the night-sky floor, docs/sky.md).
TEST_F(Sky, DayLightSamplesFollowTheSunAtTheHarbourAndInOslo) {
    SkyPass pass = createSkyPass(ctx());
    PassGuard guard{ctx(), pass};
    const GeoLocation harbour;
    const GeoLocation oslo = osloWinterSolstice();
    const WeatherPreset clear = loadWeather("clear");
    auto blueness = [](vec3 c) { return c.z / c.x; };

    const SkyLightSample noon = skyLightAt(ctx(), pass, harbour, clear, 12.0);
    const std::array<vec3, 6> clearCube = ambientCube(pass);
    std::printf("harbour 12:00: elevation %.2f, intensity %.3f, colour %.3f %.3f %.3f, ambient +z "
                "%.4f %.4f %.4f\n",
                noon.elevationDeg, noon.intensity, noon.colour.x, noon.colour.y, noon.colour.z,
                noon.ambient[sh::kSkyCubePosZ].x, noon.ambient[sh::kSkyCubePosZ].y,
                noon.ambient[sh::kSkyCubePosZ].z);
    EXPECT_TRUE(noon.isSun && noon.physicalSky);
    EXPECT_NEAR(noon.elevationDeg, solarPosition(harbour, 12.0).elevationDeg, 1e-9);
    EXPECT_GT(noon.elevationDeg, 60.0);
    EXPECT_GT(noon.intensity, 2.6f);
    EXPECT_LT(noon.intensity, 3.4f);
    EXPECT_NEAR(luminance(noon.colour), 1.0f, 1e-4f);
    for (size_t f = 0; f < 6; ++f)
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(noon.ambient[f][c],
                        clearCube[f][c] + (f == sh::kSkyCubeNegZ ? 0.0f
                                           : f == sh::kSkyCubePosZ
                                               ? kTestPi * kNightSkyFloorRadiance[c]
                                               : 0.5f * kTestPi * kNightSkyFloorRadiance[c]),
                        1e-5f + 1e-5f * clearCube[f][c])
                << "face " << f << " channel " << c;
    EXPECT_GT(blueness(noon.ambient[sh::kSkyCubePosZ]), 1.5f);

    // 18 s later the sun has moved about 0.075 degrees: no new LUTs (SkySettings::updateAngleDeg).
    const uint32_t updates = pass.updates;
    const SkyLightSample later = skyLightAt(ctx(), pass, harbour, clear, 12.005);
    EXPECT_EQ(pass.updates, updates);
    EXPECT_NEAR(later.intensity, noon.intensity, 0.01f * noon.intensity);

    const SkyLightSample grey = skyLightAt(ctx(), pass, harbour, loadWeather("overcast"), 12.0);
    EXPECT_LT(grey.intensity, 0.25f * noon.intensity);
    EXPECT_LT(blueness(grey.ambient[sh::kSkyCubePosZ]), blueness(noon.ambient[sh::kSkyCubePosZ]));

    const SkyLightSample osloMorning = skyLightAt(ctx(), pass, oslo, clear, 8.0);
    EXPECT_FALSE(osloMorning.isSun);
    EXPECT_LT(osloMorning.sunElevationDeg, -6.0);
    EXPECT_LT(osloMorning.intensity, 0.08f);
    // Oslo's winter noon: the sun at most 90 - 59.91 - 23.44 = 6.65 degrees up.
    const SkyLightSample osloNoon = skyLightAt(ctx(), pass, oslo, clear, 12.25);
    std::printf("Oslo 21 Dec 12:15: elevation %.2f, intensity %.3f, colour %.3f %.3f %.3f\n",
                osloNoon.elevationDeg, osloNoon.intensity, osloNoon.colour.x, osloNoon.colour.y,
                osloNoon.colour.z);
    EXPECT_TRUE(osloNoon.isSun);
    EXPECT_GT(osloNoon.elevationDeg, 5.0);
    EXPECT_LT(osloNoon.elevationDeg, 6.7);
    EXPECT_LT(osloNoon.intensity, 0.5f * noon.intensity);
    EXPECT_GT(osloNoon.colour.x / osloNoon.colour.z, 1.2f * noon.colour.x / noon.colour.z);
    EXPECT_LT(luminance(osloNoon.ambient[sh::kSkyCubePosZ]),
              luminance(noon.ambient[sh::kSkyCubePosZ]));

    // A version-1 preset keeps its hand-made cube and leaves the sky pass alone.
    const WeatherPreset v1 =
        loadWeather((test::testDataDir() / "weather" / "clear_v1.json").string());
    const uint32_t before = pass.updates;
    const SkyLightSample hand = skyLightAt(ctx(), pass, harbour, v1, 10.0);
    EXPECT_FALSE(hand.physicalSky);
    EXPECT_EQ(pass.updates, before);
    const WeatherState w = evaluate(v1, 10.0, harbour);
    for (size_t f = 0; f < 6; ++f) EXPECT_EQ(hand.ambient[f], w.sky.faces[f]) << f;
}
