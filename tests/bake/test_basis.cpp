// The stored basis against the Monte Carlo reference for random normals (docs/probe-basis.md,
// "Which basis"): a few navmesh probes of a small town, baked as `meridian bake` bakes them (the
// default basis, 3 bounces), reconstructed for random normals with the file's reconstruction
// (basis.h reconstructIrradianceFor) and compared with bake::referenceIrradianceAt for those
// normals. The bounds are the errors this test measured (below) plus a margin, so that a drift of
// the projection or the reconstruction fails; the other basis, measured the same way here, must
// stay worse.
#include "bake/reference.h"
#include "core/sun.h"
#include "scene/navmesh.h"
#include "scene/scene.h"
#include "shaders/shared/basis.h"
#include "worlds.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace meridian::bake::test {
namespace {

// What this test measured for the default basis (SH L1; deterministic: fixed seeds, fixed
// probes) plus a margin: sun RMS 21.1 %, sky RMS 23.4 %, energy bias sun -7.7 %, sky +4.2 %. Its 3
// probes are harder than the town's average (bench_bake --only basis: sun 15.6 %, sky 11.8 %,
// docs/probe-basis.md); the seed's basis gives 42.8 % and 41.6 % here.
constexpr double kSunRmsBound = 0.211 + 0.05;
constexpr double kSkyRmsBound = 0.234 + 0.05;
constexpr double kBiasBound = 0.077 + 0.04;

// Per normal: the error, the reference and the probe's mean reference (the bench's records).
struct Errors {
    std::vector<double> err, ref, probeMean;
    // RMS of err relative to the probe's mean, floored at 10 % of the mean over all (the bench's
    // kBasisScaleFloor: a probe the sun does not reach would turn noise into large figures).
    double rms() const {
        double sumRef = 0.0, s = 0.0;
        for (double r : ref) sumRef += r;
        const double floor = 0.1 * sumRef / double(std::max<size_t>(1, ref.size()));
        for (size_t i = 0; i < err.size(); ++i) {
            const double scale = std::max(probeMean[i], floor);
            s += err[i] * err[i] / (scale * scale);
        }
        return std::sqrt(s / double(std::max<size_t>(1, err.size())));
    }
    double bias() const {
        double e = 0.0, r = 0.0;
        for (size_t i = 0; i < err.size(); ++i) e += err[i], r += ref[i];
        return r > 0.0 ? e / r : 0.0;
    }
};

float mean3(vec3 v) {
    return (v.x + v.y + v.z) / 3.0f;
}

vec3 rebuild(int basis, vec3 n, const ProbeIrradiance& e) {
    return shared::reconstructIrradianceFor(basis, n, e.basis[0], e.basis[1], e.basis[2],
                                            e.basis[3]);
}

// One probe's normals into the sun-set and sky-set records.
void accumulate(int basis, const std::vector<vec3>& normals, const ReferenceNormals& ref,
                const ProbeFloat& p, Errors& sun, Errors& sky) {
    double meanSun = 0.0, meanSky = 0.0;
    for (size_t j = 0; j < normals.size(); ++j) {
        meanSun += mean3(ref.irradiance[j]) / double(normals.size());
        meanSky += mean3(ref.sky[j]) / double(normals.size());
    }
    for (size_t j = 0; j < normals.size(); ++j) {
        sun.err.push_back(mean3(rebuild(basis, normals[j], p.times[0])) - mean3(ref.irradiance[j]));
        sun.ref.push_back(mean3(ref.irradiance[j]));
        sun.probeMean.push_back(meanSun);
        sky.err.push_back(mean3(rebuild(basis, normals[j], p.sky)) - mean3(ref.sky[j]));
        sky.ref.push_back(mean3(ref.sky[j]));
        sky.probeMean.push_back(meanSky);
    }
}

TEST(Basis, StoredBasisMatchesMonteCarloForRandomNormals) {
    TestScene ts;
    ts.world = scene::generateTown(scene::TownParams{1, 60.0f});
    ts.light = mainLight(ts.world.location, 9.0).direction;
    ts.build();
    ts.navmesh = std::make_unique<scene::NavMesh>(scene::NavMesh::build(ts.world)); // the bench's
    BakeSettings s;
    s.times = {9.0f};
    s.basis = kDefaultBasis;
    BakeRunOptions run;
    run.quiet = true;
    run.keepFloat = true;
    run.onlyRegion = Region{vec2(-20.0f), vec2(20.0f)};
    const BakeResult r = bakeWorld(ts.scene(), s, run);
    std::vector<const ProbeFloat*> chosen;
    for (const ProbeFloat& p : r.irradiance)
        if (p.state == ProbeState::Baked) chosen.push_back(&p);
    ASSERT_GE(chosen.size(), 3u);
    const int other =
        int(kDefaultBasis) == shared::kBasisSh1 ? shared::kBasisSeed : shared::kBasisSh1;
    BakeSettings o = s;
    o.basis = uint32_t(other);
    std::mt19937 rng(7);
    std::normal_distribution<float> gauss;
    Errors sun, sky, otherSun, otherSky;
    for (size_t k = 0; k < 3; ++k) {
        const ProbeFloat& p = *chosen[k * chosen.size() / 3];
        std::vector<vec3> normals(16);
        for (vec3& n : normals)
            n = glm::normalize(vec3(gauss(rng), gauss(rng), gauss(rng)) + 1e-4f);
        const ReferenceNormals ref = referenceIrradianceAt(ts.scene(), s, p.position, ts.light,
                                                           normals, 1024, 1 + k, run.bounces);
        accumulate(int(kDefaultBasis), normals, ref, p, sun, sky);
        BakeRunOptions single = run;
        const ProbeFloat q = bakeProbeAt(ts.scene(), o, p.position, single);
        accumulate(other, normals, ref, q, otherSun, otherSky);
    }
    std::printf("basis %u: sun RMS %.2f %%, bias %+.2f %%; sky RMS %.2f %%, bias %+.2f %% (other "
                "basis: sun RMS %.2f %%, sky RMS %.2f %%)\n",
                kDefaultBasis, 100 * sun.rms(), 100 * sun.bias(), 100 * sky.rms(), 100 * sky.bias(),
                100 * otherSun.rms(), 100 * otherSky.rms());
    // The measured figures above plus a margin (48 normals, 1024 reference paths each).
    EXPECT_LT(sun.rms(), kSunRmsBound);
    EXPECT_LT(sky.rms(), kSkyRmsBound);
    EXPECT_LT(std::abs(sun.bias()), kBiasBound);
    EXPECT_LT(std::abs(sky.bias()), kBiasBound);
    EXPECT_LT(sun.rms() + sky.rms(), otherSun.rms() + otherSky.rms());
}

} // namespace
} // namespace meridian::bake::test
