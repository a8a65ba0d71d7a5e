// The 8-bit irradiance encoding and the time-of-day blend (shaders/shared/encoding.h).
#include "probes/bakefile.h"
#include "shaders/shared/encoding.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace meridian::shared {
namespace {

TEST(Encoding, RoundTripErrorWithinBound) {
    float worst = 0.0f;
    for (int i = 0; i <= 200000; ++i) {
        const float e = kIrradianceMax * float(i) / 200000.0f;
        const float back = decodeIrradiance(encodeIrradiance(e));
        const float err = std::abs(back - e);
        ASSERT_LE(err, irradianceEncodingErrorBound(e) + 1e-6f) << e;
        if (e >= 0.05f && e <= 1.0f) worst = std::max(worst, err / e);
    }
    // Relative error over the useful range [0.05, 1]: below 2.3 % (at 0.05) .. 0.55 % (at 1).
    EXPECT_LT(worst, 0.025f);
    // Bytes survive decode -> encode unchanged (an --update re-encodes neighbours' data).
    for (uint32_t q = 0; q < 256; ++q) EXPECT_EQ(encodeIrradiance(decodeIrradiance(q)), q);
    EXPECT_EQ(encodeIrradiance(-1.0f), 0u);
    EXPECT_EQ(encodeIrradiance(5.0f), 255u);
    EXPECT_FLOAT_EQ(decodeIrradiance(255), kIrradianceMax);
    EXPECT_FLOAT_EQ(decodeIrradianceUnorm(0.5f), 0.5f);
}

TEST(Encoding, ScaledCubeRootKeepsDarkValues) {
    // Against the bound the header states: at most 0.59 % of the scale anywhere, at most 2.7 % of
    // the value (2.73 %) from 1 % of the scale up; bytes survive decode -> encode.
    for (float scale : {1e-4f, 0.03f, 0.5f, 1.7f}) {
        double worstAbs = 0.0, worstRel = 0.0;
        for (int i = 0; i <= 100000; ++i) {
            const float e = scale * float(i) / 100000.0f;
            const float back = decodeIrradianceScaled(encodeIrradianceScaled(e, scale), scale);
            worstAbs = std::max(worstAbs, double(std::abs(back - e)) / scale);
            if (e >= 0.01f * scale) worstRel = std::max(worstRel, double(std::abs(back - e)) / e);
        }
        EXPECT_LT(worstAbs, 0.0059) << scale;
        EXPECT_LT(worstRel, 0.0275) << scale;
        for (uint32_t q = 0; q < 256; ++q)
            EXPECT_EQ(encodeIrradianceScaled(decodeIrradianceScaled(q, scale), scale), q) << scale;
    }
    EXPECT_EQ(encodeIrradianceScaled(1.0f, 0.0f), 0u);
    EXPECT_EQ(encodeIrradianceScaled(-1.0f, 1.0f), 0u);
    EXPECT_EQ(encodeIrradianceScaled(2.0f, 1.0f), 255u);
}

TEST(TimeBlend, BetweenAndAroundMidnight) {
    float h[kMaxBakeTimes] = {0, 3, 6, 9, 12, 15, 18, 21};
    TimeBlend b = timeBlend(h, 8, 4.5f);
    EXPECT_EQ(b.lo, 1);
    EXPECT_EQ(b.hi, 2);
    EXPECT_FLOAT_EQ(b.t, 0.5f);
    b = timeBlend(h, 8, 22.5f);
    EXPECT_EQ(b.lo, 7);
    EXPECT_EQ(b.hi, 0);
    EXPECT_FLOAT_EQ(b.t, 0.5f);
    b = timeBlend(h, 8, 12.0f);
    EXPECT_EQ(b.lo, 4);
    EXPECT_FLOAT_EQ(b.t, 0.0f);
    b = timeBlend(h, 8, 24.0f + 3.0f); // wrapped
    EXPECT_EQ(b.lo, 1);
    EXPECT_FLOAT_EQ(b.t, 0.0f);
    b = timeBlend(h, 8, -1.5f); // 22.5
    EXPECT_EQ(b.lo, 7);
    EXPECT_FLOAT_EQ(b.t, 0.5f);
    // Uneven hours: before the first baked time the span wraps from the last.
    float g[kMaxBakeTimes] = {6, 12, 20};
    b = timeBlend(g, 3, 2.0f);
    EXPECT_EQ(b.lo, 2);
    EXPECT_EQ(b.hi, 0);
    EXPECT_FLOAT_EQ(b.t, 6.0f / 10.0f);
    b = timeBlend(g, 1, 13.0f);
    EXPECT_EQ(b.lo, 0);
    EXPECT_EQ(b.hi, 0);
    EXPECT_FLOAT_EQ(b.t, 0.0f);
    // The C++ wrapper takes the bake's vector.
    TimeBlend c = probes::blendTimes({6.0f, 12.0f, 20.0f}, 2.0);
    EXPECT_EQ(c.lo, 2);
    EXPECT_FLOAT_EQ(c.t, 0.6f);
}

} // namespace
} // namespace meridian::shared
