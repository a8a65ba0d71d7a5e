// Solar position: NREL SPA (Reda & Andreas 2004, revised 2008), step by step with the paper's
// section numbers; and the main light (docs/sun-and-weather.md).
#include "core/sun.h"

#include "core/error.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <span>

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
double tanDeg(double d) {
    return std::tan(d * kDegToRad);
}

// Wraps an angle to [0, 360).
double wrap360(double deg) {
    double r = std::fmod(deg, 360.0);
    if (r < 0.0) r += 360.0;
    return r >= 360.0 ? 0.0 : r;
}

// ---- Table A4.2 of the SPA paper: periodic terms of the Earth's heliocentric longitude (L),
// latitude (B) and radius vector (R), from VSOP87 as truncated by Meeus. Each term is
// A cos(B + C * JME), A in 1e-8 radians (or AU for R).
struct Term {
    double a, b, c;
};

constexpr Term kL0[] = {
    {175347046.0, 0, 0},
    {3341656.0, 4.6692568, 6283.07585},
    {34894.0, 4.6261, 12566.1517},
    {3497.0, 2.7441, 5753.3849},
    {3418.0, 2.8289, 3.5231},
    {3136.0, 3.6277, 77713.7715},
    {2676.0, 4.4181, 7860.4194},
    {2343.0, 6.1352, 3930.2097},
    {1324.0, 0.7425, 11506.7698},
    {1273.0, 2.0371, 529.691},
    {1199.0, 1.1096, 1577.3435},
    {990, 5.233, 5884.927},
    {902, 2.045, 26.298},
    {857, 3.508, 398.149},
    {780, 1.179, 5223.694},
    {753, 2.533, 5507.553},
    {505, 4.583, 18849.228},
    {492, 4.205, 775.523},
    {357, 2.92, 0.067},
    {317, 5.849, 11790.629},
    {284, 1.899, 796.298},
    {271, 0.315, 10977.079},
    {243, 0.345, 5486.778},
    {206, 4.806, 2544.314},
    {205, 1.869, 5573.143},
    {202, 2.458, 6069.777},
    {156, 0.833, 213.299},
    {132, 3.411, 2942.463},
    {126, 1.083, 20.775},
    {115, 0.645, 0.98},
    {103, 0.636, 4694.003},
    {102, 0.976, 15720.839},
    {102, 4.267, 7.114},
    {99, 6.21, 2146.17},
    {98, 0.68, 155.42},
    {86, 5.98, 161000.69},
    {85, 1.3, 6275.96},
    {85, 3.67, 71430.7},
    {80, 1.81, 17260.15},
    {79, 3.04, 12036.46},
    {75, 1.76, 5088.63},
    {74, 3.5, 3154.69},
    {74, 4.68, 801.82},
    {70, 0.83, 9437.76},
    {62, 3.98, 8827.39},
    {61, 1.82, 7084.9},
    {57, 2.78, 6286.6},
    {56, 4.39, 14143.5},
    {56, 3.47, 6279.55},
    {52, 0.19, 12139.55},
    {52, 1.33, 1748.02},
    {51, 0.28, 5856.48},
    {49, 0.49, 1194.45},
    {41, 5.37, 8429.24},
    {41, 2.4, 19651.05},
    {39, 6.17, 10447.39},
    {37, 6.04, 10213.29},
    {37, 2.57, 1059.38},
    {36, 1.71, 2352.87},
    {36, 1.78, 6812.77},
    {33, 0.59, 17789.85},
    {30, 0.44, 83996.85},
    {30, 2.74, 1349.87},
    {25, 3.16, 4690.48},
};
constexpr Term kL1[] = {
    {628331966747.0, 0, 0},
    {206059.0, 2.678235, 6283.07585},
    {4303.0, 2.6351, 12566.1517},
    {425.0, 1.59, 3.523},
    {119.0, 5.796, 26.298},
    {109.0, 2.966, 1577.344},
    {93, 2.59, 18849.23},
    {72, 1.14, 529.69},
    {68, 1.87, 398.15},
    {67, 4.41, 5507.55},
    {59, 2.89, 5223.69},
    {56, 2.17, 155.42},
    {45, 0.4, 796.3},
    {36, 0.47, 775.52},
    {29, 2.65, 7.11},
    {21, 5.34, 0.98},
    {19, 1.85, 5486.78},
    {19, 4.97, 213.3},
    {17, 2.99, 6275.96},
    {16, 0.03, 2544.31},
    {16, 1.43, 2146.17},
    {15, 1.21, 10977.08},
    {12, 2.83, 1748.02},
    {12, 3.26, 5088.63},
    {12, 5.27, 1194.45},
    {12, 2.08, 4694},
    {11, 0.77, 553.57},
    {10, 1.3, 6286.6},
    {10, 4.24, 1349.87},
    {9, 2.7, 242.73},
    {9, 5.64, 951.72},
    {8, 5.3, 2352.87},
    {6, 2.65, 9437.76},
    {6, 4.67, 4690.48},
};
constexpr Term kL2[] = {
    {52919.0, 0, 0},   {8720.0, 1.0721, 6283.0758}, {309.0, 0.867, 12566.152}, {27, 0.05, 3.52},
    {16, 5.19, 26.3},  {16, 3.68, 155.42},          {10, 0.76, 18849.23},      {9, 2.06, 77713.77},
    {7, 0.83, 775.52}, {5, 4.66, 1577.34},          {4, 1.03, 7.11},           {4, 3.44, 5573.14},
    {3, 5.14, 796.3},  {3, 6.05, 5507.55},          {3, 1.19, 242.73},         {3, 6.12, 529.69},
    {3, 0.31, 398.15}, {3, 2.28, 553.57},           {2, 4.38, 5223.69},        {2, 3.75, 0.98},
};
constexpr Term kL3[] = {
    {289.0, 5.844, 6283.076}, {35, 0, 0},         {17, 5.49, 12566.15}, {3, 5.2, 155.42},
    {1, 4.72, 3.52},          {1, 5.3, 18849.23}, {1, 5.97, 242.73},
};
constexpr Term kL4[] = {{114.0, 3.142, 0}, {8, 4.13, 6283.08}, {1, 3.84, 12566.15}};
constexpr Term kL5[] = {{1, 3.14, 0}};

constexpr Term kB0[] = {
    {280.0, 3.199, 84334.662}, {102.0, 5.422, 5507.553}, {80, 3.88, 5223.69},
    {44, 3.7, 2352.87},        {32, 4, 1577.34},
};
constexpr Term kB1[] = {{9, 3.9, 5507.55}, {6, 1.73, 5223.69}};

constexpr Term kR0[] = {
    {100013989.0, 0, 0},
    {1670700.0, 3.0984635, 6283.07585},
    {13956.0, 3.05525, 12566.1517},
    {3084.0, 5.1985, 77713.7715},
    {1628.0, 1.1739, 5753.3849},
    {1576.0, 2.8469, 7860.4194},
    {925.0, 5.453, 11506.77},
    {542.0, 4.564, 3930.21},
    {472.0, 3.661, 5884.927},
    {346.0, 0.964, 5507.553},
    {329.0, 5.9, 5223.694},
    {307.0, 0.299, 5573.143},
    {243.0, 4.273, 11790.629},
    {212.0, 5.847, 1577.344},
    {186.0, 5.022, 10977.079},
    {175.0, 3.012, 18849.228},
    {110.0, 5.055, 5486.778},
    {98, 0.89, 6069.78},
    {86, 5.69, 15720.84},
    {86, 1.27, 161000.69},
    {65, 0.27, 17260.15},
    {63, 0.92, 529.69},
    {57, 2.01, 83996.85},
    {56, 5.24, 71430.7},
    {49, 3.25, 2544.31},
    {47, 2.58, 775.52},
    {45, 5.54, 9437.76},
    {43, 6.01, 6275.96},
    {39, 5.36, 4694},
    {38, 2.39, 8827.39},
    {37, 0.83, 19651.05},
    {37, 4.9, 12139.55},
    {36, 1.67, 12036.46},
    {35, 1.84, 2942.46},
    {33, 0.24, 7084.9},
    {32, 0.18, 5088.63},
    {32, 1.78, 398.15},
    {28, 1.21, 6286.6},
    {28, 1.9, 6279.55},
    {26, 4.59, 10447.39},
};
constexpr Term kR1[] = {
    {103019.0, 1.10749, 6283.07585},
    {1721.0, 1.0644, 12566.1517},
    {702.0, 3.142, 0},
    {32, 1.02, 18849.23},
    {31, 2.84, 5507.55},
    {25, 1.32, 5223.69},
    {18, 1.42, 1577.34},
    {10, 5.91, 10977.08},
    {9, 1.42, 6275.96},
    {9, 0.27, 5486.78},
};
constexpr Term kR2[] = {
    {4359.0, 5.7846, 6283.0758}, {124.0, 5.579, 12566.152}, {12, 3.14, 0},
    {9, 3.63, 77713.77},         {6, 1.87, 5573.14},        {3, 5.47, 18849.23},
};
constexpr Term kR3[] = {{145.0, 4.273, 6283.076}, {7, 3.92, 12566.15}};
constexpr Term kR4[] = {{4, 2.56, 6283.08}};

// ---- Table A4.3: periodic terms for the nutation in longitude and obliquity (IAU 1980 theory,
// as truncated by Meeus). Y are the multipliers of X0..X4 (D, M, M', F, Ω); a + b*JCE is the
// sine coefficient of Δψ and c + d*JCE the cosine coefficient of Δε, in 0.0001 arcsec.
struct NutationTerm {
    int y[5];
    double a, b, c, d;
};
constexpr NutationTerm kNutation[] = {
    {{0, 0, 0, 0, 1}, -171996, -174.2, 92025, 8.9},
    {{-2, 0, 0, 2, 2}, -13187, -1.6, 5736, -3.1},
    {{0, 0, 0, 2, 2}, -2274, -0.2, 977, -0.5},
    {{0, 0, 0, 0, 2}, 2062, 0.2, -895, 0.5},
    {{0, 1, 0, 0, 0}, 1426, -3.4, 54, -0.1},
    {{0, 0, 1, 0, 0}, 712, 0.1, -7, 0},
    {{-2, 1, 0, 2, 2}, -517, 1.2, 224, -0.6},
    {{0, 0, 0, 2, 1}, -386, -0.4, 200, 0},
    {{0, 0, 1, 2, 2}, -301, 0, 129, -0.1},
    {{-2, -1, 0, 2, 2}, 217, -0.5, -95, 0.3},
    {{-2, 0, 1, 0, 0}, -158, 0, 0, 0},
    {{-2, 0, 0, 2, 1}, 129, 0.1, -70, 0},
    {{0, 0, -1, 2, 2}, 123, 0, -53, 0},
    {{2, 0, 0, 0, 0}, 63, 0, 0, 0},
    {{0, 0, 1, 0, 1}, 63, 0.1, -33, 0},
    {{2, 0, -1, 2, 2}, -59, 0, 26, 0},
    {{0, 0, -1, 0, 1}, -58, -0.1, 32, 0},
    {{0, 0, 1, 2, 1}, -51, 0, 27, 0},
    {{-2, 0, 2, 0, 0}, 48, 0, 0, 0},
    {{0, 0, -2, 2, 1}, 46, 0, -24, 0},
    {{2, 0, 0, 2, 2}, -38, 0, 16, 0},
    {{0, 0, 2, 2, 2}, -31, 0, 13, 0},
    {{0, 0, 2, 0, 0}, 29, 0, 0, 0},
    {{-2, 0, 1, 2, 2}, 29, 0, -12, 0},
    {{0, 0, 0, 2, 0}, 26, 0, 0, 0},
    {{-2, 0, 0, 2, 0}, -22, 0, 0, 0},
    {{0, 0, -1, 2, 1}, 21, 0, -10, 0},
    {{0, 2, 0, 0, 0}, 17, -0.1, 0, 0},
    {{2, 0, -1, 0, 1}, 16, 0, -8, 0},
    {{-2, 2, 0, 2, 2}, -16, 0.1, 7, 0},
    {{0, 1, 0, 0, 1}, -15, 0, 9, 0},
    {{-2, 0, 1, 0, 1}, -13, 0, 7, 0},
    {{0, -1, 0, 0, 1}, -12, 0, 6, 0},
    {{0, 0, 2, -2, 0}, 11, 0, 0, 0},
    {{2, 0, -1, 2, 1}, -10, 0, 5, 0},
    {{2, 0, 1, 2, 2}, -8, 0, 3, 0},
    {{0, 1, 0, 2, 2}, 7, 0, -3, 0},
    {{-2, 1, 1, 0, 0}, -7, 0, 0, 0},
    {{0, -1, 0, 2, 2}, -7, 0, 3, 0},
    {{2, 0, 0, 2, 1}, -7, 0, 3, 0},
    {{2, 0, 1, 0, 0}, 6, 0, 0, 0},
    {{-2, 0, 2, 2, 2}, 6, 0, -3, 0},
    {{-2, 0, 1, 2, 1}, 6, 0, -3, 0},
    {{2, 0, -2, 0, 1}, -6, 0, 3, 0},
    {{2, 0, 0, 0, 1}, -6, 0, 3, 0},
    {{0, -1, 1, 0, 0}, 5, 0, 0, 0},
    {{-2, -1, 0, 2, 1}, -5, 0, 3, 0},
    {{-2, 0, 0, 0, 1}, -5, 0, 3, 0},
    {{0, 0, 2, 2, 1}, -5, 0, 3, 0},
    {{-2, 0, 2, 0, 1}, 4, 0, 0, 0},
    {{-2, 1, 0, 2, 1}, 4, 0, 0, 0},
    {{0, 0, 1, -2, 0}, 4, 0, 0, 0},
    {{-1, 0, 1, 0, 0}, -4, 0, 0, 0},
    {{-2, 1, 0, 0, 0}, -4, 0, 0, 0},
    {{1, 0, 0, 0, 0}, -4, 0, 0, 0},
    {{0, 0, 1, 2, 0}, 3, 0, 0, 0},
    {{0, 0, -2, 2, 2}, -3, 0, 0, 0},
    {{-1, -1, 1, 0, 0}, -3, 0, 0, 0},
    {{0, 1, 1, 0, 0}, -3, 0, 0, 0},
    {{0, -1, 1, 2, 2}, -3, 0, 0, 0},
    {{2, -1, -1, 2, 2}, -3, 0, 0, 0},
    {{0, 0, 3, 2, 2}, -3, 0, 0, 0},
    {{2, -1, 0, 2, 2}, -3, 0, 0, 0},
};

// Eq. 9-11: one series sum, then the polynomial in JME of the series sums, in 1e-8 units.
double seriesSum(std::span<const Term> terms, double jme) {
    double sum = 0.0;
    for (const Term& t : terms) sum += t.a * std::cos(t.b + t.c * jme);
    return sum;
}
double earthValue(std::initializer_list<std::span<const Term>> series, double jme) {
    double sum = 0.0, power = 1.0;
    for (std::span<const Term> s : series) {
        sum += seriesSum(s, jme) * power;
        power *= jme;
    }
    return sum / 1e8;
}

double polynomial3(double a, double b, double c, double d, double x) {
    return ((d * x + c) * x + b) * x + a; // a + b x + c x^2 + d x^3
}

bool isLeapYear(int y) {
    return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
}

int daysInMonth(int year, int month) {
    static constexpr int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    return month == 2 && isLeapYear(year) ? 29 : kDays[month - 1];
}

void requireValid(const GeoLocation& where) {
    std::string problem = geoLocationProblem(where);
    if (!problem.empty()) fail("{}", problem);
}

} // namespace

std::string geoLocationProblem(const GeoLocation& w) {
    if (!(w.latitudeDeg >= -90.0 && w.latitudeDeg <= 90.0))
        return fmt::format("latitude {} outside [-90, 90] degrees", w.latitudeDeg);
    if (!(w.longitudeDeg >= -180.0 && w.longitudeDeg <= 180.0))
        return fmt::format("longitude {} outside [-180, 180] degrees", w.longitudeDeg);
    if (w.year < -2000 || w.year > 6000)
        return fmt::format("year {} outside [-2000, 6000]", w.year);
    if (w.month < 1 || w.month > 12) return fmt::format("month {} outside [1, 12]", w.month);
    if (w.day < 1 || w.day > daysInMonth(w.year, w.month))
        return fmt::format("{:04}-{:02}: day {} does not exist", w.year, w.month, w.day);
    if (!(w.timezoneHours >= -18.0 && w.timezoneHours <= 18.0))
        return fmt::format("time zone {} outside [-18, 18] hours", w.timezoneHours);
    return {};
}

double julianDay(int year, int month, int day, double utHours) {
    // Meeus, Astronomical Algorithms (2nd ed.), eq. 7.1; SPA eq. 4. The Gregorian correction B
    // applies from 1582-10-15 on (JD 2299160.5), as in the SPA.
    double y = year, m = month;
    if (month < 3) {
        y -= 1.0;
        m += 12.0;
    }
    double jd = std::floor(365.25 * (y + 4716.0)) + std::floor(30.6001 * (m + 1.0)) + day +
                utHours / 24.0 - 1524.5;
    if (jd > 2299160.0) {
        double a = std::floor(y / 100.0);
        jd += 2.0 - a + std::floor(a / 4.0);
    }
    return jd;
}

double deltaTSeconds(double y) {
    // Espenak & Meeus (2006), "Polynomial expressions for Delta T".
    if (y >= 1900.0 && y < 1920.0) {
        double t = y - 1900.0;
        return -2.79 + t * (1.494119 + t * (-0.0598939 + t * (0.0061966 - 0.000197 * t)));
    }
    if (y >= 1920.0 && y < 1941.0) {
        double t = y - 1920.0;
        return 21.20 + t * (0.84493 + t * (-0.076100 + t * 0.0020936));
    }
    if (y >= 1941.0 && y < 1961.0) {
        double t = y - 1950.0;
        return 29.07 + 0.407 * t - t * t / 233.0 + t * t * t / 2547.0;
    }
    if (y >= 1961.0 && y < 1986.0) {
        double t = y - 1975.0;
        return 45.45 + 1.067 * t - t * t / 260.0 - t * t * t / 718.0;
    }
    if (y >= 1986.0 && y < 2005.0) {
        double t = y - 2000.0;
        return 63.86 + t * (0.3345 + t * (-0.060374 +
                                          t * (0.0017275 + t * (0.000651814 + t * 0.00002373599))));
    }
    if (y >= 2005.0 && y < 2050.0) {
        double t = y - 2000.0;
        return 62.92 + t * (0.32217 + t * 0.005589);
    }
    double u = (y - 1820.0) / 100.0;
    if (y >= 2050.0 && y < 2150.0) return -20.0 + 32.0 * u * u - 0.5628 * (2150.0 - y);
    return -20.0 + 32.0 * u * u;
}

namespace {

// The time scales of the SPA's section 3.1.
struct SpaTimes {
    double jd = 0.0;  // Julian day (UT)
    double jc = 0.0;  // Julian century
    double jce = 0.0; // Julian ephemeris century
    double jme = 0.0; // Julian ephemeris millennium
};

// 3.1: time scales. UT = local - time zone (+ ΔUT1); JDE = JD + ΔT / 86400.
SpaTimes spaTimes(const SpaInput& in) {
    SpaTimes t;
    const double utHours =
        in.hour + in.minute / 60.0 + (in.second + in.deltaUt1Seconds) / 3600.0 - in.timezoneHours;
    t.jd = julianDay(in.year, in.month, in.day, utHours);
    const double jde = t.jd + in.deltaTSeconds / 86400.0;
    t.jc = (t.jd - 2451545.0) / 36525.0;
    t.jce = (jde - 2451545.0) / 36525.0;
    t.jme = t.jce / 10.0;
    return t;
}

// 3.4: nutation in longitude and obliquity (degrees) into r. X0..X4: mean elongation of the
// moon from the sun, mean anomaly of the sun, of the moon, the moon's argument of latitude,
// longitude of its ascending node (degrees).
void spaNutation(double jce, SpaResult& r) {
    const double x[5] = {
        polynomial3(297.85036, 445267.111480, -0.0019142, 1.0 / 189474.0, jce),
        polynomial3(357.52772, 35999.050340, -0.0001603, -1.0 / 300000.0, jce),
        polynomial3(134.96298, 477198.867398, 0.0086972, 1.0 / 56250.0, jce),
        polynomial3(93.27191, 483202.017538, -0.0036825, 1.0 / 327270.0, jce),
        polynomial3(125.04452, -1934.136261, 0.0020708, 1.0 / 450000.0, jce),
    };
    double sumPsi = 0.0, sumEps = 0.0;
    for (const NutationTerm& t : kNutation) {
        double arg = 0.0;
        for (int j = 0; j < 5; ++j) arg += x[j] * t.y[j];
        sumPsi += (t.a + t.b * jce) * sinDeg(arg);
        sumEps += (t.c + t.d * jce) * cosDeg(arg);
    }
    r.nutationLongitudeDeg = sumPsi / 36000000.0;
    r.nutationObliquityDeg = sumEps / 36000000.0;
}

// 3.5: true obliquity of the ecliptic (Laskar's polynomial in U = JME / 10, arcseconds) plus the
// nutation in obliquity, degrees.
double spaTrueObliquity(double jme, double dEps) {
    const double u = jme / 10.0;
    const double eps0 =
        84381.448 +
        u * (-4680.93 +
             u * (-1.55 +
                  u * (1999.25 +
                       u * (-51.38 +
                            u * (-249.67 +
                                 u * (-39.05 +
                                      u * (7.12 + u * (27.87 + u * (5.79 + u * 2.45)))))))));
    return eps0 / 3600.0 + dEps;
}

// 3.3, 3.6-3.11: the sun's geocentric position (from r's heliocentric position, nutation and
// obliquity): apparent longitude, right ascension, declination and the observer's local hour
// angle, into r.
void spaGeocentric(const SpaTimes& t, const SpaInput& in, SpaResult& r) {
    // 3.3: geocentric longitude and latitude.
    const double theta = wrap360(r.heliocentricLongitudeDeg + 180.0);
    const double beta = -r.heliocentricLatitudeDeg;
    const double dPsi = r.nutationLongitudeDeg;
    const double eps = r.trueObliquityDeg;

    // 3.6-3.7: aberration correction and apparent sun longitude.
    const double dTau = -20.4898 / (3600.0 * r.radiusAu);
    const double lambda = theta + dPsi + dTau;
    r.apparentLongitudeDeg = lambda;

    // 3.8: apparent sidereal time at Greenwich.
    const double jc = t.jc;
    const double nu0 = wrap360(280.46061837 + 360.98564736629 * (t.jd - 2451545.0) +
                               jc * jc * (0.000387933 - jc / 38710000.0));
    const double nu = nu0 + dPsi * cosDeg(eps);

    // 3.9-3.10: geocentric right ascension and declination.
    const double alpha = wrap360(
        std::atan2(sinDeg(lambda) * cosDeg(eps) - tanDeg(beta) * sinDeg(eps), cosDeg(lambda)) *
        kRadToDeg);
    const double delta =
        std::asin(sinDeg(beta) * cosDeg(eps) + cosDeg(beta) * sinDeg(eps) * sinDeg(lambda)) *
        kRadToDeg;
    r.rightAscensionDeg = alpha;
    r.declinationDeg = delta;

    // 3.11: observer local hour angle (longitude east positive).
    r.hourAngleDeg = wrap360(nu + in.longitudeDeg - alpha);
}

// 3.12-3.15: the topocentric position (from r's geocentric one): declination and hour angle
// with the sun's parallax, elevation, zenith (with and without refraction) and azimuth, into r.
void spaTopocentric(const SpaInput& in, SpaResult& r) {
    const double R = r.radiusAu;
    const double H = r.hourAngleDeg;
    const double delta = r.declinationDeg;
    // 3.12: topocentric right ascension and declination (parallax of the sun, with the
    // observer on the reference ellipsoid at height E).
    const double xi = 8.794 / (3600.0 * R);
    const double phi = in.latitudeDeg;
    const double uu = std::atan(0.99664719 * tanDeg(phi));
    const double xx = std::cos(uu) + in.elevationM / 6378140.0 * cosDeg(phi);
    const double yy = 0.99664719 * std::sin(uu) + in.elevationM / 6378140.0 * sinDeg(phi);
    const double dAlpha =
        std::atan2(-xx * sinDeg(xi) * sinDeg(H), cosDeg(delta) - xx * sinDeg(xi) * cosDeg(H)) *
        kRadToDeg;
    const double deltaPrime = std::atan2((sinDeg(delta) - yy * sinDeg(xi)) * cosDeg(dAlpha),
                                         cosDeg(delta) - xx * sinDeg(xi) * cosDeg(H)) *
                              kRadToDeg;
    const double hPrime = H - dAlpha;
    r.topocentricDeclinationDeg = deltaPrime;
    r.topocentricHourAngleDeg = hPrime;

    // 3.14: topocentric elevation without refraction, e0.
    const double e0 = std::asin(std::clamp(sinDeg(phi) * sinDeg(deltaPrime) +
                                               cosDeg(phi) * cosDeg(deltaPrime) * cosDeg(hPrime),
                                           -1.0, 1.0)) *
                      kRadToDeg;
    r.elevationDeg = e0;
    r.zenithDeg = 90.0 - e0;

    // 3.14.2-3.14.4: the paper's atmospheric refraction correction (only for apparentZenithDeg;
    // the renderer uses the geometric position). Applied while the sun is above -(radius +
    // refraction at the horizon), as in the paper.
    double dE = 0.0;
    if (e0 >= -(0.26667 + 0.5667))
        dE = (in.pressureMbar / 1010.0) * (283.0 / (273.0 + in.temperatureC)) * 1.02 /
             (60.0 * tanDeg(e0 + 10.3 / (e0 + 5.11)));
    r.apparentZenithDeg = 90.0 - (e0 + dE);

    // 3.15: topocentric azimuth. Γ is measured westward from south; Φ = Γ + 180 from north.
    const double gamma = std::atan2(sinDeg(hPrime), cosDeg(hPrime) * sinDeg(phi) -
                                                        tanDeg(deltaPrime) * cosDeg(phi)) *
                         kRadToDeg;
    r.azimuthDeg = wrap360(gamma + 180.0);
}

} // namespace

// The SPA's stages in the paper's order (its section numbers in each stage).
SpaResult spaCompute(const SpaInput& in) {
    SpaResult r;
    const SpaTimes t = spaTimes(in);
    r.julianDay = t.jd;

    // 3.2: Earth heliocentric longitude, latitude (radians -> degrees) and radius vector.
    r.heliocentricLongitudeDeg =
        wrap360(earthValue({kL0, kL1, kL2, kL3, kL4, kL5}, t.jme) * kRadToDeg);
    r.heliocentricLatitudeDeg = earthValue({kB0, kB1}, t.jme) * kRadToDeg;
    r.radiusAu = earthValue({kR0, kR1, kR2, kR3, kR4}, t.jme);

    spaNutation(t.jce, r);
    r.trueObliquityDeg = spaTrueObliquity(t.jme, r.nutationObliquityDeg);
    spaGeocentric(t, in, r);
    spaTopocentric(in, r);
    return r;
}

vec3 directionFromAzimuthElevation(double azimuthDeg, double elevationDeg) {
    const double ce = cosDeg(elevationDeg);
    return glm::normalize(vec3(float(ce * sinDeg(azimuthDeg)), float(ce * cosDeg(azimuthDeg)),
                               float(sinDeg(elevationDeg))));
}

CelestialPosition solarPosition(const GeoLocation& where, double localHours) {
    requireValid(where);
    if (!std::isfinite(localHours)) fail("solar position: hour {} is not a number", localHours);
    SpaInput in;
    in.year = where.year;
    in.month = where.month;
    in.day = where.day;
    // Whole days roll the date through the Julian day, which is linear in `day`.
    const double dayOffset = std::floor(localHours / 24.0);
    const double hours = localHours - dayOffset * 24.0;
    in.day = where.day + int(dayOffset);
    in.hour = 0;
    in.minute = 0;
    in.second = hours * 3600.0;
    in.timezoneHours = where.timezoneHours;
    in.deltaUt1Seconds = 0.0;
    in.deltaTSeconds =
        deltaTSeconds(where.year + (where.month - 0.5) / 12.0); // mid-month is plenty: ΔT
                                                                // changes < 1 s a year
    in.latitudeDeg = where.latitudeDeg;
    in.longitudeDeg = where.longitudeDeg;
    in.elevationM = 0.0;
    SpaResult r = spaCompute(in);
    CelestialPosition p;
    p.elevationDeg = r.elevationDeg;
    p.zenithDeg = r.zenithDeg;
    p.azimuthDeg = r.azimuthDeg;
    p.direction = directionFromAzimuthElevation(r.azimuthDeg, r.elevationDeg);
    return p;
}

CelestialPosition solarPosition(const GeoLocation& where, int hour, int minute, double second) {
    return solarPosition(where, hour + minute / 60.0 + second / 3600.0);
}

// ---- main light ------------------------------------------------------------------------------

namespace {

double smoothstep(double edge0, double edge1, double x) {
    double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

// The direction of a body for lighting: its elevation raised to at least
// kMinLightElevationDeg, so that a main light never shines from below the ground.
glm::dvec3 lightDirection(double azimuthDeg, double elevationDeg) {
    const double e = std::max(elevationDeg, MainLightModel::kMinLightElevationDeg);
    const double ce = cosDeg(e);
    return {ce * sinDeg(azimuthDeg), ce * cosDeg(azimuthDeg), sinDeg(e)};
}

// Spherical linear interpolation of unit vectors, t = 0 gives a, 1 gives b. Opposite vectors
// turn through the zenith (+Z), or through +X when they are themselves vertical.
glm::dvec3 slerp(glm::dvec3 a, glm::dvec3 b, double t) {
    const double d = std::clamp(glm::dot(a, b), -1.0, 1.0);
    if (d > 0.9999995) return glm::normalize(glm::mix(a, b, t));
    glm::dvec3 ortho;
    double angle;
    if (d < -0.9999995) {
        glm::dvec3 up(0.0, 0.0, 1.0);
        if (std::abs(a.z) > 0.99) up = glm::dvec3(1.0, 0.0, 0.0);
        ortho = glm::normalize(up - a * glm::dot(up, a));
        angle = 3.14159265358979323846;
    } else {
        ortho = glm::normalize(b - a * d);
        angle = std::acos(d);
    }
    return glm::normalize(a * std::cos(angle * t) + ortho * std::sin(angle * t));
}

} // namespace

MainLight mainLight(const GeoLocation& where, double hour) {
    using M = MainLightModel;
    MainLight light;
    light.sun = solarPosition(where, hour);
    light.moon = lunarPosition(where, hour);

    // Night light: the moon while it is up; otherwise a stand-in 60° high, opposite the sun in
    // azimuth (where a full moon would be). Between the two, a turn along the great circle as
    // the moon's elevation goes from kMoonDownDeg to kMoonUpDeg.
    const glm::dvec3 standIn =
        lightDirection(wrap360(light.sun.azimuthDeg + 180.0), M::kStandInElevationDeg);
    const glm::dvec3 moon = lightDirection(light.moon.azimuthDeg, light.moon.elevationDeg);
    const double moonWeight = smoothstep(M::kMoonDownDeg, M::kMoonUpDeg, light.moon.elevationDeg);
    const glm::dvec3 night = slerp(standIn, moon, moonWeight);

    // Day to night: w = smoothstep over the sun's elevation from kNightElevationDeg to
    // kDayElevationDeg; the direction turns from the night light to the sun as w goes 0 -> 1 and
    // the intensity is (2w - 1)^2, which is 0 at w = 1/2 and 1 at both ends, with zero slope there.
    const double w = smoothstep(M::kNightElevationDeg, M::kDayElevationDeg, light.sun.elevationDeg);
    const glm::dvec3 sun = lightDirection(light.sun.azimuthDeg, light.sun.elevationDeg);
    const glm::dvec3 dir = slerp(night, sun, w);
    light.direction = vec3(dir);
    light.sunWeight = float(w);
    light.isSun = w >= 0.5;
    light.intensityScale = float((2.0 * w - 1.0) * (2.0 * w - 1.0));
    return light;
}

} // namespace meridian
