// Sun, moon and main light: published reference values, an independent cross-check, and cases
// whose answer is known by hand.
#include "core/error.h"
#include "core/sun.h"

#include <gtest/gtest.h>

#include <cmath>

namespace meridian {
namespace {

constexpr double kD2R = M_PI / 180.0;

double angleBetweenDeg(vec3 a, vec3 b) {
    return std::acos(
               std::clamp(double(glm::dot(glm::normalize(a), glm::normalize(b))), -1.0, 1.0)) /
           kD2R;
}

double azimuthDiff(double a, double b) {
    double d = std::fmod(std::abs(a - b), 360.0);
    return d > 180.0 ? 360.0 - d : d;
}

// The worked example of the SPA paper (Reda & Andreas 2008, table A5.1): Golden, Colorado,
// 2003-10-17 12:30:30 local (UTC-7), ΔT = 67 s, 1830.14 m, 820 mbar, 11 °C. The paper's
// zenith angle θ includes refraction; its geometric elevation e0 is 39.872046°.
TEST(Spa, PaperWorkedExample) {
    SpaInput in; // the defaults are the paper's example
    SpaResult r = spaCompute(in);
    EXPECT_NEAR(r.julianDay, 2452930.312847, 1e-6);
    EXPECT_NEAR(r.heliocentricLongitudeDeg, 24.0182616917, 1e-8);
    EXPECT_NEAR(r.heliocentricLatitudeDeg, -0.0001011219, 1e-9);
    EXPECT_NEAR(r.radiusAu, 0.9965422974, 1e-9);
    EXPECT_NEAR(r.nutationLongitudeDeg, -0.00399840, 1e-8);
    EXPECT_NEAR(r.nutationObliquityDeg, 0.00166657, 1e-8);
    EXPECT_NEAR(r.trueObliquityDeg, 23.440465, 1e-6);
    EXPECT_NEAR(r.apparentLongitudeDeg, 204.0085519281, 1e-8);
    EXPECT_NEAR(r.rightAscensionDeg, 202.22741, 1e-5);
    EXPECT_NEAR(r.declinationDeg, -9.31434, 1e-5);
    EXPECT_NEAR(r.hourAngleDeg, 11.105900, 1e-5);
    EXPECT_NEAR(r.topocentricDeclinationDeg, -9.316179, 1e-6);
    // H' = H - Δα with the paper's Δα = -0.000369°.
    EXPECT_NEAR(r.topocentricHourAngleDeg, 11.105900 + 0.000369, 2e-6);
    EXPECT_NEAR(r.elevationDeg, 39.872046, 1e-6);
    EXPECT_NEAR(r.zenithDeg, 90.0 - 39.872046, 1e-6);
    EXPECT_NEAR(r.apparentZenithDeg, 50.11162, 1e-5);
    EXPECT_NEAR(r.azimuthDeg, 194.34024, 1e-5);
}

// Meeus, Astronomical Algorithms (2nd ed.), example 25.b: 1992-10-13 0h TD, apparent
// α = 13h13m30.749s, δ = -7°47'01.74" from the full VSOP87 theory. The SPA's truncated series
// must agree to its stated 0.0003°.
TEST(Spa, MeeusExample25b) {
    SpaInput in;
    in.year = 1992, in.month = 10, in.day = 13, in.hour = 0, in.minute = 0, in.second = 0;
    in.timezoneHours = 0.0;
    in.deltaTSeconds = 0.0; // the example is given in TD
    SpaResult r = spaCompute(in);
    EXPECT_NEAR(r.rightAscensionDeg, (13.0 + 13.0 / 60.0 + 30.749 / 3600.0) * 15.0, 3e-4);
    EXPECT_NEAR(r.declinationDeg, -(7.0 + 47.0 / 60.0 + 1.74 / 3600.0), 3e-4);
}

// Equinoxes and a solstice (instants from the published tables, to the minute, UTC): the sun's
// apparent longitude is 0° / 90° there. The sun moves 0.0007° a minute, so 0.001° is tight.
TEST(Spa, EquinoxAndSolsticeInstants) {
    struct Case {
        int year, month, day, hour, minute;
        double longitude;
    };
    const Case cases[] = {
        {2000, 3, 20, 7, 35, 0.0},   // March equinox 2000
        {2024, 3, 20, 3, 6, 0.0},    // March equinox 2024
        {2024, 6, 20, 20, 51, 90.0}, // June solstice 2024
    };
    for (const Case& c : cases) {
        SpaInput in;
        in.year = c.year, in.month = c.month, in.day = c.day, in.hour = c.hour,
        in.minute = c.minute, in.second = 0;
        in.timezoneHours = 0.0;
        in.deltaTSeconds = deltaTSeconds(c.year + (c.month - 0.5) / 12.0);
        SpaResult r = spaCompute(in);
        double d = std::remainder(r.apparentLongitudeDeg - c.longitude, 360.0);
        EXPECT_NEAR(d, 0.0, 1e-3) << c.year << "-" << c.month;
        if (c.longitude == 0.0) {
            EXPECT_NEAR(r.declinationDeg, 0.0, 5e-4);
        }
    }
}

TEST(Spa, DeltaTModel) {
    // Espenak & Meeus table values: 1950 29.07 s, 1975 45.45 s, 2000 63.86 s; continuous at
    // the ends of the pieces.
    EXPECT_NEAR(deltaTSeconds(1950.0), 29.07, 1e-9);
    EXPECT_NEAR(deltaTSeconds(1975.0), 45.45, 1e-9);
    EXPECT_NEAR(deltaTSeconds(2000.0), 63.86, 1e-9);
    for (double y : {1920.0, 1941.0, 1961.0, 1986.0, 2005.0, 2050.0})
        EXPECT_NEAR(deltaTSeconds(y - 1e-6), deltaTSeconds(y + 1e-6), 1.0) << y;
}

// The NOAA Solar Calculator's formulas (its spreadsheet; Meeus-based low-accuracy sun,
// accuracy about 0.01° in declination and a few seconds of time in the equation of time),
// written out independently here: the SPA must agree with it to 0.03° in zenith and azimuth at
// any date from 1950 to 2100, anywhere.
struct NoaaPosition {
    double zenith, azimuth;
};
NoaaPosition noaaSolarPosition(double lat, double lon, double jd, double localMinutes, double tz) {
    auto s = [](double d) { return std::sin(d * kD2R); };
    auto c = [](double d) { return std::cos(d * kD2R); };
    const double jc = (jd - 2451545.0) / 36525.0;
    const double l0 = std::fmod(280.46646 + jc * (36000.76983 + jc * 0.0003032), 360.0);
    const double m = 357.52911 + jc * (35999.05029 - 0.0001537 * jc);
    const double e = 0.016708634 - jc * (0.000042037 + 0.0000001267 * jc);
    const double ctr = s(m) * (1.914602 - jc * (0.004817 + 0.000014 * jc)) +
                       s(2 * m) * (0.019993 - 0.000101 * jc) + s(3 * m) * 0.000289;
    const double appLong = l0 + ctr - 0.00569 - 0.00478 * s(125.04 - 1934.136 * jc);
    const double obliq =
        23.0 + (26.0 + (21.448 - jc * (46.815 + jc * (0.00059 - jc * 0.001813))) / 60.0) / 60.0 +
        0.00256 * c(125.04 - 1934.136 * jc);
    const double decl = std::asin(s(obliq) * s(appLong)) / kD2R;
    const double y = std::pow(std::tan(obliq / 2.0 * kD2R), 2.0);
    const double eot = 4.0 / kD2R *
                       (y * s(2 * l0) - 2 * e * s(m) + 4 * e * y * s(m) * c(2 * l0) -
                        0.5 * y * y * s(4 * l0) - 1.25 * e * e * s(2 * m));
    double tst = std::fmod(localMinutes + eot + 4.0 * lon - 60.0 * tz, 1440.0);
    if (tst < 0) tst += 1440.0;
    const double ha = tst / 4.0 < 0 ? tst / 4.0 + 180.0 : tst / 4.0 - 180.0;
    const double zen = std::acos(s(lat) * s(decl) + c(lat) * c(decl) * c(ha)) / kD2R;
    const double a =
        std::acos(std::clamp((s(lat) * c(zen) - s(decl)) / (c(lat) * s(zen)), -1.0, 1.0)) / kD2R;
    const double az = ha > 0 ? std::fmod(a + 180.0, 360.0) : std::fmod(540.0 - a, 360.0);
    return {zen, az};
}

TEST(Sun, AgreesWithNoaaFrom1950To2100) {
    struct Place {
        double lat, lon, tz;
    };
    const Place places[] = {
        {18.0, -76.8, -5.0},          // the default harbour
        {39.742476, -105.1786, -7.0}, // Golden, Colorado
        {51.4779, -0.0015, 0.0},      // Greenwich
        {-33.8688, 151.2093, 10.0},   // Sydney
        {69.6492, 18.9553, 1.0},      // Tromsø
        {0.0, 0.0, 0.0},
        {-54.8, -68.3, -3.0}, // Ushuaia
    };
    double worstZenith = 0.0, worstAzimuth = 0.0;
    int compared = 0;
    for (int year = 1950; year <= 2100; year += 10)
        for (int month : {1, 3, 6, 9, 12})
            for (const Place& p : places)
                for (double hour = 0.5; hour < 24.0; hour += 2.75) {
                    GeoLocation g;
                    g.latitudeDeg = p.lat, g.longitudeDeg = p.lon, g.timezoneHours = p.tz;
                    g.year = year, g.month = month, g.day = 11;
                    CelestialPosition spa = solarPosition(g, hour);
                    double jd = julianDay(year, month, 11, hour - p.tz);
                    NoaaPosition noaa = noaaSolarPosition(p.lat, p.lon, jd, hour * 60.0, p.tz);
                    double dz = std::abs(spa.zenithDeg - noaa.zenith);
                    worstZenith = std::max(worstZenith, dz);
                    EXPECT_LT(dz, 0.03) << year << "-" << month << " " << p.lat << " " << hour;
                    // Azimuth is ill-conditioned within a few degrees of the zenith.
                    if (spa.zenithDeg > 5.0) {
                        double da = azimuthDiff(spa.azimuthDeg, noaa.azimuth);
                        worstAzimuth = std::max(worstAzimuth, da * std::sin(spa.zenithDeg * kD2R));
                        EXPECT_LT(da, 0.03 / std::sin(spa.zenithDeg * kD2R) + 0.01)
                            << year << "-" << month << " " << p.lat << " " << hour;
                    }
                    ++compared;
                }
    EXPECT_GT(compared, 3000);
    RecordProperty("worst_zenith_diff_deg", std::to_string(worstZenith));
    RecordProperty("worst_azimuth_arc_diff_deg", std::to_string(worstAzimuth));
}

TEST(Sun, EquinoxNoonAtTheEquatorIsOverhead) {
    GeoLocation g;
    g.latitudeDeg = 0.0, g.longitudeDeg = 0.0, g.timezoneHours = 0.0;
    g.year = 2024, g.month = 3, g.day = 20;
    CelestialPosition noon = solarPosition(g, 12.0);
    EXPECT_LT(noon.zenithDeg, 2.0); // the equation of time puts transit ~7 minutes later
    double best = 90.0;
    for (double h = 11.5; h < 12.5; h += 1.0 / 120.0)
        best = std::min(best, solarPosition(g, h).zenithDeg);
    EXPECT_LT(best, 0.2); // at transit: |declination| + the half-minute step
}

TEST(Sun, PolarNightInTromso) {
    GeoLocation g;
    g.latitudeDeg = 69.6492, g.longitudeDeg = 18.9553, g.timezoneHours = 1.0;
    g.year = 2023, g.month = 12, g.day = 21;
    double highest = -90.0;
    for (double h = 0.0; h < 24.0; h += 0.1)
        highest = std::max(highest, solarPosition(g, h).elevationDeg);
    EXPECT_LT(highest, 0.0);
    // 90 - 69.65 - 23.44 = -3.09° at transit.
    EXPECT_NEAR(highest, 90.0 - 69.6492 - 23.437, 0.1);
    // And midnight sun in June.
    g.month = 6;
    double lowest = 90.0;
    for (double h = 0.0; h < 24.0; h += 0.1)
        lowest = std::min(lowest, solarPosition(g, h).elevationDeg);
    EXPECT_GT(lowest, 0.0);
}

TEST(Sun, SydneyJuneNoonSunIsNorth) {
    GeoLocation g;
    g.latitudeDeg = -33.8688, g.longitudeDeg = 151.2093, g.timezoneHours = 10.0;
    g.year = 2024, g.month = 6, g.day = 21;
    CelestialPosition p = solarPosition(g, 12.0);
    EXPECT_LT(azimuthDiff(p.azimuthDeg, 0.0), 5.0) << p.azimuthDeg;
    EXPECT_NEAR(p.elevationDeg, 90.0 - 33.8688 - 23.44, 0.5);
    EXPECT_GT(p.direction.y, 0.0f); // +Y is north
}

TEST(Sun, RisesInTheEastSetsInTheWest) {
    GeoLocation g; // the default harbour, 21 June
    CelestialPosition morning = solarPosition(g, 6.5);
    CelestialPosition evening = solarPosition(g, 17.5);
    EXPECT_GT(morning.elevationDeg, 0.0);
    EXPECT_GT(morning.direction.x, 0.5f);  // east
    EXPECT_LT(evening.direction.x, -0.5f); // west
    EXPECT_LT(solarPosition(g, 2.0).elevationDeg, -20.0);
}

TEST(Sun, DirectionMatchesAzimuthAndElevation) {
    GeoLocation g;
    for (double h = 0.25; h < 24.0; h += 1.5) {
        CelestialPosition p = solarPosition(g, h);
        EXPECT_NEAR(glm::length(p.direction), 1.0f, 1e-6f);
        EXPECT_NEAR(p.zenithDeg + p.elevationDeg, 90.0, 1e-9);
        EXPECT_NEAR(std::asin(p.direction.z) / kD2R, p.elevationDeg, 1e-4);
        double az = std::atan2(p.direction.x, p.direction.y) / kD2R;
        EXPECT_LT(azimuthDiff(az < 0 ? az + 360.0 : az, p.azimuthDeg), 1e-3);
        EXPECT_GE(p.azimuthDeg, 0.0);
        EXPECT_LT(p.azimuthDeg, 360.0);
    }
    EXPECT_NEAR(glm::distance(directionFromAzimuthElevation(90.0, 0.0), vec3(1, 0, 0)), 0.0f,
                1e-6f);
    EXPECT_NEAR(glm::distance(directionFromAzimuthElevation(180.0, 45.0),
                              vec3(0, -std::sqrt(0.5f), std::sqrt(0.5f))),
                0.0f, 1e-6f);
}

TEST(Sun, HoursRollOverTheDate) {
    GeoLocation g;
    GeoLocation next = g;
    next.day += 1;
    CelestialPosition a = solarPosition(g, 24.0 + 3.25);
    CelestialPosition b = solarPosition(next, 3.25);
    EXPECT_NEAR(a.zenithDeg, b.zenithDeg, 1e-9);
    CelestialPosition c = solarPosition(g, -2.0);
    GeoLocation prev = g;
    prev.day -= 1;
    EXPECT_NEAR(c.azimuthDeg, solarPosition(prev, 22.0).azimuthDeg, 1e-9);
    EXPECT_NEAR(solarPosition(g, 7, 30, 36.0).zenithDeg, solarPosition(g, 7.51).zenithDeg, 1e-9);
}

TEST(Sun, InvalidLocationsAreErrors) {
    GeoLocation g;
    g.latitudeDeg = 91.0;
    EXPECT_THROW(solarPosition(g, 12.0), Error);
    EXPECT_NE(geoLocationProblem(g).find("latitude"), std::string::npos);
    g = {};
    g.month = 2, g.day = 29, g.year = 2023;
    EXPECT_NE(geoLocationProblem(g).find("day 29"), std::string::npos);
    g.year = 2024;
    EXPECT_EQ(geoLocationProblem(g), "");
    g = {};
    g.longitudeDeg = -181.0;
    EXPECT_THROW(lunarPosition(g, 1.0), Error);
    g = {};
    EXPECT_THROW(solarPosition(g, std::nan("")), Error);
}

// Meeus example 47.a: 1992-04-12 0h TD, geocentric λ = 133.162655°, β = -3.229126°, distance
// 368409.7 km. The low-precision formulae promise 0.3° and 0.2°.
TEST(Moon, LowPrecisionFormulaeMatchMeeus47a) {
    LunarEcliptic e = lunarEcliptic(julianDay(1992, 4, 12, 0.0));
    EXPECT_NEAR(e.longitudeDeg, 133.162655, 0.3);
    EXPECT_NEAR(e.latitudeDeg, -3.229126, 0.2);
    EXPECT_NEAR(e.distanceEarthRadii * 6378.14, 368409.7, 368409.7 * 0.005);
}

TEST(Moon, FullMoonIsOppositeTheSun) {
    // Full moon of 2024-06-22 01:08 UTC: at local midnight (4 hours later) in the harbour the
    // moon is high in the south and the sun is far below; their directions are nearly opposite.
    GeoLocation g;
    g.year = 2024, g.month = 6, g.day = 21;
    const double hour = 24.0;
    CelestialPosition moon = lunarPosition(g, hour);
    CelestialPosition sun = solarPosition(g, hour);
    EXPECT_GT(moon.elevationDeg, 20.0);
    // Opposite to within the moon's latitude (|β| < 5.2°) + parallax (< 1°) + 4 hours of the
    // moon's motion (2°) + model error.
    EXPECT_GT(angleBetweenDeg(moon.direction, sun.direction), 180.0 - 9.0);
    EXPECT_NEAR(glm::length(moon.direction), 1.0f, 1e-6f);
}

TEST(MainLight, SunByDay) {
    GeoLocation g;
    MainLight l = mainLight(g, 12.0);
    EXPECT_TRUE(l.isSun);
    EXPECT_FLOAT_EQ(l.sunWeight, 1.0f);
    EXPECT_FLOAT_EQ(l.intensityScale, 1.0f);
    EXPECT_LT(angleBetweenDeg(l.direction, l.sun.direction), 1e-3);
}

TEST(MainLight, MoonOrStandInByNight) {
    // Full moon night: the moon is the light while it is well up.
    GeoLocation full;
    full.year = 2024, full.month = 6, full.day = 21;
    int moonLit = 0;
    for (double h = 20.0; h < 28.0; h += 0.25) {
        MainLight l = mainLight(full, h);
        if (l.sun.elevationDeg > -10.0 || l.moon.elevationDeg < 8.0) continue;
        EXPECT_FALSE(l.isSun);
        EXPECT_FLOAT_EQ(l.intensityScale, 1.0f);
        EXPECT_LT(angleBetweenDeg(l.direction, l.moon.direction), 1e-3) << h;
        ++moonLit;
    }
    EXPECT_GT(moonLit, 10);

    // New moon (2024-07-05): the moon is down at night, the stand-in is 60° up, opposite the sun.
    GeoLocation dark;
    dark.year = 2024, dark.month = 7, dark.day = 5;
    int standIn = 0;
    for (double h = 20.0; h < 28.0; h += 0.25) {
        MainLight l = mainLight(dark, h);
        if (l.sun.elevationDeg > -10.0 || l.moon.elevationDeg > -1.0) continue;
        EXPECT_NEAR(std::asin(l.direction.z) / kD2R, 60.0, 1e-3) << h;
        double az = std::atan2(l.direction.x, l.direction.y) / kD2R;
        EXPECT_LT(azimuthDiff(az, l.sun.azimuthDeg + 180.0), 1e-2) << h;
        EXPECT_FLOAT_EQ(l.intensityScale, 1.0f);
        ++standIn;
    }
    EXPECT_GT(standIn, 10);
}

TEST(MainLight, HandOverIsContinuousAndNeverFromBelow) {
    for (int day : {21, 25, 28}) { // several moon phases
        GeoLocation g;
        g.year = 2024, g.month = 6, g.day = day;
        const double step = 0.5 / 60.0; // 30 s
        MainLight prev = mainLight(g, 17.5);
        int flips = 0;
        float lowest = 1.0f;
        for (double h = 17.5 + step; h < 20.5; h += step) {
            MainLight l = mainLight(g, h);
            // Lipschitz in the sun's elevation e: w = smoothstep over 8° has slope <= 1.5 / 8
            // per degree and (2w - 1)^2 has slope <= 4 |w'|, so in one step the weight moves at
            // most 0.1875 |Δe| and the intensity 0.75 |Δe|. In 30 s the light turns a few
            // degrees at most.
            const double de = std::abs(l.sun.elevationDeg - prev.sun.elevationDeg);
            EXPECT_LE(std::abs(prev.sunWeight - l.sunWeight), 0.1875 * de + 1e-5) << h;
            EXPECT_LE(std::abs(prev.intensityScale - l.intensityScale), 0.75 * de + 1e-5) << h;
            EXPECT_LT(angleBetweenDeg(prev.direction, l.direction), 4.0) << day << " " << h;
            EXPECT_GE(l.direction.z, std::sin(2.0 * kD2R) - 1e-5) << h;
            EXPECT_NEAR(glm::length(l.direction), 1.0f, 1e-5f);
            flips += prev.isSun != l.isSun;
            lowest = std::min(lowest, l.intensityScale);
            prev = l;
        }
        EXPECT_EQ(flips, 1) << day; // one hand-over at dusk
        EXPECT_LT(lowest, 0.01f);   // it dims to (almost exactly) zero in the middle
        EXPECT_FALSE(prev.isSun);
        EXPECT_FLOAT_EQ(prev.intensityScale, 1.0f); // full night light afterwards
    }
}

TEST(MainLight, AlwaysAUnitDirectionAboveTheHorizon) {
    GeoLocation tromso;
    tromso.latitudeDeg = 69.6492, tromso.longitudeDeg = 18.9553, tromso.timezoneHours = 1.0;
    tromso.year = 2023, tromso.month = 12, tromso.day = 21;
    for (const GeoLocation& g : {GeoLocation{}, tromso})
        for (double h = 0.0; h < 24.0; h += 0.2) {
            MainLight l = mainLight(g, h);
            EXPECT_NEAR(glm::length(l.direction), 1.0f, 1e-5f);
            EXPECT_GE(l.direction.z, std::sin(2.0 * kD2R) - 1e-5);
            EXPECT_GE(l.intensityScale, 0.0f);
            EXPECT_LE(l.intensityScale, 1.0f);
        }
}

} // namespace
} // namespace meridian
