// Sun and moon positions, and the main light of a world at an hour of the day.
// Direction vectors point towards the body, in world axes (+X east, +Y north, +Z up).
// Azimuth is measured clockwise from north.
//
// Sun: NREL Solar Position Algorithm (I. Reda, A. Andreas, "Solar position algorithm for solar
// radiation applications", Solar Energy 76(5), 577-589, 2004; NREL/TP-560-34302, revised 2008).
// Moon: the low-precision formulae of the Astronomical Almanac (section D), with topocentric
// parallax. The models and the main-light hand-over are described in docs/sun-and-weather.md.
#pragma once

#include "core/math.h"

#include <string>

namespace meridian {

// Where and when on Earth a world is. Defaults: a Caribbean harbour (about 18° N, 77° W) in
// summer, local time UTC-5.
struct GeoLocation {
    double latitudeDeg = 18.0;
    double longitudeDeg = -76.8;
    int year = 2026;
    int month = 6;
    int day = 21;
    double timezoneHours = -5.0;
};

struct CelestialPosition {
    double zenithDeg = 0.0;           // geometric topocentric zenith angle, no refraction
    double azimuthDeg = 0.0;          // clockwise from north, [0, 360)
    double elevationDeg = 0.0;        // 90 - zenith
    vec3 direction{0.0f, 0.0f, 1.0f}; // unit vector towards the body
};

// What is wrong with a location, or "" when it is valid: latitude in [-90, 90], longitude in
// [-180, 180], a real Gregorian date in years [-2000, 6000] (the SPA's range), time zone in
// [-18, 18] hours.
std::string geoLocationProblem(const GeoLocation& where);

// Sun at `localHours` (hours after local midnight of where's date, in where's time zone; may be
// fractional, negative or past 24: the date rolls over). Throws Error for an invalid location.
// Accuracy of the model: 0.0003° (SPA); of this implementation, with the ΔT model below, better
// than 0.001° for 1950-2100 (tests/core/test_sun.cpp).
CelestialPosition solarPosition(const GeoLocation& where, double localHours);
CelestialPosition solarPosition(const GeoLocation& where, int hour, int minute, double second);

// Moon at `localHours`, topocentric, no refraction. Accuracy about 0.3° (the formulae's own).
CelestialPosition lunarPosition(const GeoLocation& where, double localHours);

// Direction towards a body from azimuth (clockwise from north) and elevation, both in degrees.
vec3 directionFromAzimuthElevation(double azimuthDeg, double elevationDeg);

// ΔT = TT - UT in seconds for a decimal year: the polynomials of Espenak & Meeus (NASA, "Five
// Millennium Canon of Solar Eclipses", 2006) from 1900 to 2150, their long-term parabola
// outside.
double deltaTSeconds(double decimalYear);

// Every input of the SPA and the intermediate values the paper tabulates, so that the worked
// example of the paper (its table A5.1) can be checked step by step.
struct SpaInput {
    int year = 2003, month = 10, day = 17;
    int hour = 12, minute = 30;
    double second = 30.0;
    double timezoneHours = -7.0;
    double deltaUt1Seconds = 0.0; // UT1 - UTC
    double deltaTSeconds = 67.0;  // TT - UT
    double latitudeDeg = 39.742476;
    double longitudeDeg = -105.1786;
    double elevationM = 1830.14; // observer height above sea level
    double pressureMbar = 820.0; // only for apparentZenithDeg
    double temperatureC = 11.0;  // only for apparentZenithDeg
};

struct SpaResult {
    double julianDay = 0.0;                 // JD (UT)
    double heliocentricLongitudeDeg = 0.0;  // L
    double heliocentricLatitudeDeg = 0.0;   // B
    double radiusAu = 0.0;                  // R, Earth-Sun distance
    double nutationLongitudeDeg = 0.0;      // Δψ
    double nutationObliquityDeg = 0.0;      // Δε
    double trueObliquityDeg = 0.0;          // ε
    double apparentLongitudeDeg = 0.0;      // λ
    double rightAscensionDeg = 0.0;         // α, geocentric
    double declinationDeg = 0.0;            // δ, geocentric
    double hourAngleDeg = 0.0;              // H, observer local hour angle, geocentric
    double topocentricDeclinationDeg = 0.0; // δ'
    double topocentricHourAngleDeg = 0.0;   // H'
    double elevationDeg = 0.0;              // e0, topocentric, geometric (no refraction)
    double zenithDeg = 0.0;                 // 90 - e0
    double apparentZenithDeg = 0.0;         // θ of the paper: with its refraction correction
    double azimuthDeg = 0.0;                // Φ, clockwise from north
};

// The full SPA. `solarPosition` calls it with ΔT from deltaTSeconds, ΔUT1 = 0 and sea level.
SpaResult spaCompute(const SpaInput& input);

// Geocentric ecliptic coordinates of the moon at a Julian day (UT), from the low-precision
// formulae (for tests against published ephemerides).
struct LunarEcliptic {
    double longitudeDeg = 0.0;
    double latitudeDeg = 0.0;
    double distanceEarthRadii = 0.0;
};
LunarEcliptic lunarEcliptic(double julianDay);

// Julian day (UT) of a Gregorian calendar date and UT hours (Meeus, Astronomical Algorithms,
// eq. 7.1).
double julianDay(int year, int month, int day, double utHours);

// The main light: the one directional light that casts shadows and that the probes are baked
// for. The sun by day, the moon by night; when the moon is down too, a stand-in "night light"
// high in the sky so that the night is never unlit. Between day and night there is a smooth
// hand-over while the sun's geometric elevation goes from +2° to -6° (sunset to the end of civil
// twilight): the direction turns along the great circle from the day light to the night light
// and the intensity dips to 0 half-way. Depends only on place, date and hour, never on weather.
struct MainLight {
    vec3 direction{0.0f, 0.0f, 1.0f}; // towards the light, unit
    float sunWeight = 1.0f;           // 1 sun .. 0 night light (moon or stand-in)
    bool isSun = true;                // sunWeight >= 0.5
    float intensityScale = 1.0f;      // 0..1: 1 away from the hand-over, 0 at its middle
    CelestialPosition sun, moon;      // where both bodies really are
};

// Constants of the main-light model (degrees of elevation), documented in
// docs/sun-and-weather.md.
struct MainLightModel {
    static constexpr double kDayElevationDeg = 2.0;      // sun at or above: pure sun
    static constexpr double kNightElevationDeg = -6.0;   // sun at or below: pure night light
    static constexpr double kMinLightElevationDeg = 2.0; // a light direction is never lower
    static constexpr double kMoonUpDeg = 6.0;            // moon above: pure moon
    static constexpr double kMoonDownDeg = 0.0;          // moon below: pure stand-in
    static constexpr double kStandInElevationDeg = 60.0; // stand-in: 60° up, opposite the sun
};

MainLight mainLight(const GeoLocation& where, double hour);

} // namespace meridian
