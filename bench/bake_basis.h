// bench_bake --only basis (docs/probe-basis.md, "Which basis"): at a sample of the navmesh town's
// probes, the irradiance for random normals rebuilt from
//   seed     the seed's 4 values (irradiance facing b_i) with the squared-cosine blend,
//   seed/L1  the same 4 values blended as a linear function (basis.h basisWeightsSh1),
//   sh1      SH L1: the 4 values of the SH L1 projection (basis 1, 12 numbers as the seed's),
//   cube     the 6-direction ambient cube (irradiance facing +-X, +-Y, +-Z; 18 numbers) with the
//            HL2 blend E(n) = sum_a n_a^2 E(sign(n_a) a) (McTaggart, GDC 2004),
// each projected by the baker from the same captured radiance (bakeProbeAt with the projection
// overridden), against the Monte Carlo reference's irradiance for those normals
// (bake::referenceIrradianceAt, the same bounces and the sky of unit radiance). Errors are
// relative to the mean reference irradiance of the probe over its normals (so that dark normals
// weigh what they carry; floored, see kBasisScaleFloor), per component: the sun set, the sky set,
// and sun + w * sky with w the ratio of the sky's horizontal irradiance to the sun's (--sky-weight,
// default 0.15: a clear day).
#pragma once

#include "bake/baker.h"
#include "bake/reference.h"
#include "bench/bench_report.h"
#include "shaders/shared/basis.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace meridian::bench {

struct BasisBenchOptions {
    uint32_t probes = 16;    // probes sampled from the town's baked ones
    uint32_t normals = 24;   // random normals per probe
    uint32_t samples = 2048; // reference paths per normal
    uint32_t bounces = bake::kDefaultBounces;
    float skyWeight = 0.15f;
    std::vector<float> hours{9.0f, 15.0f};
};

// The values behind one row of the table (one basis, one component): per normal of a probe-time,
// the error, the reference, its standard error and the probe-time's mean reference.
struct BasisError {
    std::vector<double> err, ref, noise, probeMean;
};

// A probe-time's errors are relative to its own mean reference irradiance, but never to less
// than this fraction of the mean over all probe-times: a probe that the sun does not reach at
// that hour (mean sun set near 0) would otherwise turn noise into hundreds of percent.
inline constexpr double kBasisScaleFloor = 0.1;

inline float basisMean3(vec3 v) {
    return (v.x + v.y + v.z) / 3.0f;
}

// Per normal, the 4 reconstructions (seed, seed/L1, sh1, cube) of one component.
inline std::array<vec3, 4> basisReconstructions(vec3 n, const probes::ProbeIrradiance& seed,
                                                const probes::ProbeIrradiance& sh1,
                                                const probes::ProbeIrradiance& cubeA,
                                                const probes::ProbeIrradiance& cubeB) {
    const auto& s = seed.basis;
    std::array<vec3, 4> stored;
    for (int i = 0; i < 4; ++i) stored[size_t(i)] = glm::max(sh1.basis[size_t(i)], vec3(0.0f));
    // cubeA holds +X, -X, +Y, -Y; cubeB +Z, -Z.
    const vec3 cube = n.x * n.x * (n.x >= 0.0f ? cubeA.basis[0] : cubeA.basis[1]) +
                      n.y * n.y * (n.y >= 0.0f ? cubeA.basis[2] : cubeA.basis[3]) +
                      n.z * n.z * (n.z >= 0.0f ? cubeB.basis[0] : cubeB.basis[1]);
    return {shared::reconstructIrradiance(n, s[0], s[1], s[2], s[3]),
            shared::reconstructIrradianceFor(shared::kBasisSh1, n, s[0], s[1], s[2], s[3]),
            shared::reconstructIrradianceFor(shared::kBasisSh1, n, stored[0], stored[1], stored[2],
                                             stored[3]),
            cube};
}

// Adds one probe-time's normals to err[basis][component] (component 0 sun, 1 sky, 2 sum).
inline void basisAccumulate(const std::vector<vec3>& normals, const bake::ReferenceNormals& ref,
                            const std::array<bake::ProbeFloat, 4>& baked, size_t t, float skyWeight,
                            BasisError err[4][3]) {
    const size_t m = normals.size();
    std::vector<std::array<float, 3>> refs(m), noise(m);
    std::vector<std::array<std::array<float, 3>, 4>> recon(m);
    double mean[3] = {};
    for (size_t j = 0; j < m; ++j) {
        const float sun = basisMean3(ref.irradiance[j]), sky = basisMean3(ref.sky[j]);
        refs[j] = {sun, sky, sun + skyWeight * sky};
        const float nSun = basisMean3(ref.stdError[j]), nSky = basisMean3(ref.skyStdError[j]);
        noise[j] = {nSun, nSky, std::sqrt(nSun * nSun + skyWeight * skyWeight * nSky * nSky)};
        const auto rs = basisReconstructions(normals[j], baked[0].times[t], baked[1].times[t],
                                             baked[2].times[t], baked[3].times[t]);
        const auto rk = basisReconstructions(normals[j], baked[0].sky, baked[1].sky, baked[2].sky,
                                             baked[3].sky);
        for (size_t b = 0; b < 4; ++b) {
            const float a = basisMean3(rs[b]), k = basisMean3(rk[b]);
            recon[j][b] = {a, k, a + skyWeight * k};
        }
        for (int c = 0; c < 3; ++c) mean[c] += refs[j][size_t(c)] / double(m);
    }
    for (int c = 0; c < 3; ++c)
        for (size_t j = 0; j < m; ++j)
            for (size_t b = 0; b < 4; ++b) {
                BasisError& e = err[b][c];
                e.err.push_back(double(recon[j][b][size_t(c)]) - refs[j][size_t(c)]);
                e.ref.push_back(refs[j][size_t(c)]);
                e.noise.push_back(noise[j][size_t(c)]);
                e.probeMean.push_back(mean[c]);
            }
}

// mean |e|, RMS e and the RMS of the reference's standard error, e relative to the probe-time's
// scale; energy bias = sum of errors / sum of references.
// perNormal: the RMS of e relative to each normal's own reference (floored at 10 % of the
// probe-time's mean), which counts a dim normal's error in full.
struct BasisFigures {
    double mean = 0.0, rms = 0.0, bias = 0.0, noise = 0.0, perNormal = 0.0;
};
inline BasisFigures basisFigures(const BasisError& e) {
    BasisFigures f;
    const size_t n = e.err.size();
    if (n == 0) return f;
    double sumRef = 0.0, sumErr = 0.0;
    for (size_t i = 0; i < n; ++i) sumRef += e.ref[i], sumErr += e.err[i];
    const double floor = kBasisScaleFloor * sumRef / double(n);
    for (size_t i = 0; i < n; ++i) {
        const double scale = std::max(e.probeMean[i], floor);
        if (!(scale > 0.0)) continue;
        f.mean += std::abs(e.err[i]) / scale / double(n);
        f.rms += e.err[i] * e.err[i] / (scale * scale) / double(n);
        f.noise += e.noise[i] * e.noise[i] / (scale * scale) / double(n);
        const double own = std::max(e.ref[i], kBasisScaleFloor * scale);
        f.perNormal += e.err[i] * e.err[i] / (own * own) / double(n);
    }
    f.perNormal = std::sqrt(f.perNormal);
    f.rms = std::sqrt(f.rms);
    f.noise = std::sqrt(f.noise);
    f.bias = sumRef > 0.0 ? sumErr / sumRef : 0.0;
    return f;
}

inline void basisPrint(const BasisError err[4][3], size_t probeTimes, const BasisBenchOptions& o,
                       Report& report) {
    const char* names[4] = {"seed (4 values, squared-cosine blend)",
                            "seed values, linear (L1) blend", "SH L1 (basis 1, 12 numbers)",
                            "ambient cube (6 directions, 18 numbers)"};
    const char* comps[3] = {"sun", "sky", "sum"};
    fmt::print(
        "basis comparison: {} probe-times x {} random normals, reference {} paths per normal, "
        "{} bounces; errors relative to the probe-time's mean reference irradiance (at least "
        "{} of the mean over all); sum = sun + {} sky\n",
        probeTimes, o.normals, o.samples, o.bounces, kBasisScaleFloor, o.skyWeight);
    fmt::print("  {:40s} {:>5s} {:>9s} {:>9s} {:>12s} {:>11s}\n", "basis", "part", "mean |e|",
               "RMS", "energy bias", "RMS/normal");
    for (int b = 0; b < 4; ++b)
        for (int c = 0; c < 3; ++c) {
            const BasisFigures f = basisFigures(err[b][c]);
            const double mean = 100.0 * f.mean, rms = 100.0 * f.rms, bias = 100.0 * f.bias;
            fmt::print("  {:40s} {:>5s} {:8.2f} % {:8.2f} % {:+10.2f} % {:9.2f} %\n",
                       c == 0 ? names[b] : "", comps[c], mean, rms, bias, 100.0 * f.perNormal);
            const std::string l = std::string("basis ") + names[b] + ", " + comps[c];
            report.add(l + ": mean |error|", mean, "%");
            report.add(l + ": RMS error", rms, "%");
            report.add(l + ": energy bias", bias, "%");
            report.add(l + ": RMS error per normal", 100.0 * f.perNormal, "%");
        }
    for (int c = 0; c < 3; ++c) {
        const double noise = 100.0 * basisFigures(err[0][c]).noise;
        fmt::print("  reference noise (RMS standard error), {}: {:.2f} %\n", comps[c], noise);
        report.add(std::string("basis reference noise, ") + comps[c], noise, "%");
    }
}

// The 4 projections each probe is baked with: seed, SH L1, cube +-X +-Y, cube +-Z.
inline std::array<bake::Projection, 4> basisBenchProjections() {
    std::array<bake::Projection, 4> p{bake::basisProjection(0), bake::basisProjection(1), {}, {}};
    p[2].directions = {vec3(1, 0, 0), vec3(-1, 0, 0), vec3(0, 1, 0), vec3(0, -1, 0)};
    p[3].directions = {vec3(0, 0, 1), vec3(0, 0, -1), vec3(0, 0, 1), vec3(0, 0, -1)};
    return p;
}

// `positions`: the town's baked probes; `scene` its world.
inline void basisReport(const bake::BakeScene& scene, const std::vector<vec3>& positions,
                        const BasisBenchOptions& o, Report& report) {
    probes::BakeSettings settings;
    settings.times = o.hours;
    bake::BakeRunOptions run;
    run.bounces = o.bounces;
    run.quiet = true;
    const std::array<bake::Projection, 4> projections = basisBenchProjections();
    BasisError err[4][3];
    std::mt19937 rng(12345);
    std::normal_distribution<float> gauss;
    size_t probeTimes = 0;
    const size_t step = std::max<size_t>(1, positions.size() / std::max(1u, o.probes));
    for (size_t i = step / 2;
         i < positions.size() && probeTimes < size_t(o.probes) * o.hours.size(); i += step) {
        std::array<bake::ProbeFloat, 4> baked;
        for (size_t k = 0; k < 4; ++k) {
            run.projection = projections[k];
            baked[k] = bake::bakeProbeAt(scene, settings, positions[i], run);
        }
        if (baked[0].state != probes::ProbeState::Baked) continue;
        std::vector<vec3> normals(o.normals);
        for (vec3& n : normals) {
            do n = vec3(gauss(rng), gauss(rng), gauss(rng));
            while (glm::dot(n, n) < 1e-6f);
            n = glm::normalize(n);
        }
        for (size_t t = 0; t < o.hours.size(); ++t) {
            const vec3 light = bake::bakeLightDirection(scene, o.hours[t]);
            const bake::ReferenceNormals ref = bake::referenceIrradianceAt(
                scene, settings, positions[i], light, normals, o.samples, 1 + i, o.bounces);
            basisAccumulate(normals, ref, baked, t, o.skyWeight, err);
            ++probeTimes;
        }
    }
    basisPrint(err, probeTimes, o, report);
}

} // namespace meridian::bench
