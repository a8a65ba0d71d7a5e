// probes/lights.h: the light at an hour of a bake. Sky-model records give mainLight itself;
// art-directed ones are lerped with the probes' time-blend weight (checked against the closed
// form of a normalized lerp), opposite directions hold the nearer record.
#include "probes/lights.h"

#include "core/error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace meridian::probes {
namespace {

TEST(Lights, SkyModelRecordsGiveTheMainLightOfTheHour) {
    const GeoLocation where;
    const std::vector<float> times{6.0f, 18.0f};
    const std::vector<BakedLight> sky = lightsFor(where, times);
    EXPECT_FALSE(hasArtDirectedLight(sky));
    for (double hour : {3.0, 9.5, 12.0, 17.0}) {
        const MainLight a = lightAtHour(sky, times, where, hour);
        const MainLight b = mainLight(where, hour);
        EXPECT_EQ(a.direction, b.direction) << hour;
        EXPECT_EQ(a.intensityScale, b.intensityScale) << hour;
    }
}

TEST(Lights, ArtDirectedRecordsAreLerpedByTheTimeBlend) {
    const std::vector<float> times{6.0f, 18.0f};
    const std::vector<BakedLight> l =
        artDirectedLights({vec3(2, 0, 0), vec3(0, 0, 5)}, times, "test");
    ASSERT_TRUE(hasArtDirectedLight(l));
    // 9 h: t = 3/12 -> normalize(0.75 (1,0,0) + 0.25 (0,0,1)).
    const vec3 d = lightAtHour(l, times, GeoLocation{}, 9.0).direction;
    const float len = std::sqrt(0.75f * 0.75f + 0.25f * 0.25f);
    EXPECT_NEAR(d.x, 0.75f / len, 1e-6f);
    EXPECT_NEAR(d.y, 0.0f, 1e-6f);
    EXPECT_NEAR(d.z, 0.25f / len, 1e-6f);
    // Through midnight: 0 h is half-way from 18 h to 6 h.
    const vec3 m = lightAtHour(l, times, GeoLocation{}, 0.0).direction;
    EXPECT_NEAR(m.x, std::sqrt(0.5f), 1e-6f);
    EXPECT_NEAR(m.z, std::sqrt(0.5f), 1e-6f);
    EXPECT_EQ(lightAtHour(l, times, GeoLocation{}, 12.0).intensityScale, 1.0f);
}

TEST(Lights, OppositeDirectionsHoldTheNearerRecord) {
    const std::vector<float> times{6.0f, 18.0f};
    const std::vector<BakedLight> l =
        artDirectedLights({vec3(1, 0, 0), vec3(-1, 0, 0)}, times, "test");
    EXPECT_EQ(lightAtHour(l, times, GeoLocation{}, 11.0).direction, vec3(1, 0, 0));
    EXPECT_EQ(lightAtHour(l, times, GeoLocation{}, 12.0).direction, vec3(-1, 0, 0));
    EXPECT_EQ(lightAtHour(l, times, GeoLocation{}, 13.0).direction, vec3(-1, 0, 0));
}

TEST(Lights, BadDirectionsAreRefused) {
    const std::vector<float> times{12.0f};
    EXPECT_THROW(artDirectedLights({vec3(0)}, times, "t"), Error);
    EXPECT_THROW(artDirectedLights({vec3(NAN, 0, 1)}, times, "t"), Error);
    EXPECT_THROW(artDirectedLights({vec3(0, 0, 1), vec3(1, 0, 0)}, times, "t"), Error);
}

} // namespace
} // namespace meridian::probes
