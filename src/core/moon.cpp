// Moon position: the low-precision formulae of the Astronomical Almanac (section D, "Low
// precision formulas for the Moon's coordinates"; valid 1900-2100 with errors below 0.3° in
// longitude, 0.2° in latitude, 0.003° in horizontal parallax), with the topocentric correction
// the same section gives. The moon is 60 Earth radii away, so parallax moves it up to ~1°:
// more than the formulae's own error, and so it is applied.
#include "core/error.h"
#include "core/sun.h"

#include <cmath>

namespace meridian {

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

double sinDeg(double d) {
    return std::sin(d * kDegToRad);
}
double cosDeg(double d) {
    return std::cos(d * kDegToRad);
}

double wrap360(double deg) {
    double r = std::fmod(deg, 360.0);
    if (r < 0.0) r += 360.0;
    return r >= 360.0 ? 0.0 : r;
}

} // namespace

LunarEcliptic lunarEcliptic(double jd) {
    const double t = (jd - 2451545.0) / 36525.0;
    LunarEcliptic e;
    e.longitudeDeg =
        wrap360(218.32 + 481267.881 * t + 6.29 * sinDeg(135.0 + 477198.87 * t) -
                1.27 * sinDeg(259.3 - 413335.36 * t) + 0.66 * sinDeg(235.7 + 890534.22 * t) +
                0.21 * sinDeg(269.9 + 954397.74 * t) - 0.19 * sinDeg(357.5 + 35999.05 * t) -
                0.11 * sinDeg(186.5 + 966404.03 * t));
    e.latitudeDeg = 5.13 * sinDeg(93.3 + 483202.02 * t) + 0.28 * sinDeg(228.2 + 960400.89 * t) -
                    0.28 * sinDeg(318.3 + 6003.15 * t) - 0.17 * sinDeg(217.6 - 407332.21 * t);
    const double parallax =
        0.9508 + 0.0518 * cosDeg(135.0 + 477198.87 * t) + 0.0095 * cosDeg(259.3 - 413335.36 * t) +
        0.0078 * cosDeg(235.7 + 890534.22 * t) + 0.0028 * cosDeg(269.9 + 954397.74 * t);
    e.distanceEarthRadii = 1.0 / sinDeg(parallax);
    return e;
}

CelestialPosition lunarPosition(const GeoLocation& where, double localHours) {
    std::string problem = geoLocationProblem(where);
    if (!problem.empty()) fail("{}", problem);
    if (!std::isfinite(localHours)) fail("lunar position: hour {} is not a number", localHours);

    const double jd =
        julianDay(where.year, where.month, where.day, localHours - where.timezoneHours);
    const double t = (jd - 2451545.0) / 36525.0;
    const LunarEcliptic ecl = lunarEcliptic(jd);

    // Geocentric equatorial direction cosines. The mean obliquity of the date (Meeus eq. 22.2,
    // first two terms) keeps the rotation right over centuries.
    const double eps = 23.439291 - 0.0130042 * t;
    const double cb = cosDeg(ecl.latitudeDeg), sb = sinDeg(ecl.latitudeDeg);
    const double cl = cosDeg(ecl.longitudeDeg), sl = sinDeg(ecl.longitudeDeg);
    const double l = cb * cl;
    const double m = cosDeg(eps) * cb * sl - sinDeg(eps) * sb;
    const double n = sinDeg(eps) * cb * sl + cosDeg(eps) * sb;

    // Local mean sidereal time (IAU 1982 GMST, as in the SPA's eq. 28, plus east longitude).
    const double lst = wrap360(280.46061837 + 360.98564736629 * (jd - 2451545.0) +
                               t * t * (0.000387933 - t / 38710000.0) + where.longitudeDeg);

    // Topocentric: subtract the observer's position on the reference ellipsoid (Earth radii).
    const double phi = where.latitudeDeg;
    const double u = std::atan(0.99664719 * std::tan(phi * kDegToRad));
    const double rhoCos = std::cos(u), rhoSin = 0.99664719 * std::sin(u);
    const double r = ecl.distanceEarthRadii;
    const double x = r * l - rhoCos * cosDeg(lst);
    const double y = r * m - rhoCos * sinDeg(lst);
    const double z = r * n - rhoSin;
    const double alpha = std::atan2(y, x) * kRadToDeg;
    const double delta = std::asin(z / std::sqrt(x * x + y * y + z * z)) * kRadToDeg;

    // Horizontal coordinates from the hour angle.
    const double h = lst - alpha;
    const double sinE = sinDeg(phi) * sinDeg(delta) + cosDeg(phi) * cosDeg(delta) * cosDeg(h);
    CelestialPosition p;
    p.elevationDeg = std::asin(std::clamp(sinE, -1.0, 1.0)) * kRadToDeg;
    p.zenithDeg = 90.0 - p.elevationDeg;
    p.azimuthDeg =
        wrap360(std::atan2(-cosDeg(delta) * sinDeg(h),
                           sinDeg(delta) * cosDeg(phi) - cosDeg(delta) * cosDeg(h) * sinDeg(phi)) *
                kRadToDeg);
    p.direction = directionFromAzimuthElevation(p.azimuthDeg, p.elevationDeg);
    return p;
}

} // namespace meridian
