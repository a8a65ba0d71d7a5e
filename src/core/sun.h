// Sun and moon positions, and the main light of a world at an hour of the day.
// Direction vectors point towards the body, in world axes (+X east, +Y north, +Z up).
// Azimuth is measured clockwise from north.
#pragma once

#include "core/math.h"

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
    double zenithDeg = 0.0;    // geometric topocentric zenith angle, no refraction
    double azimuthDeg = 0.0;   // clockwise from north, [0, 360)
    double elevationDeg = 0.0; // 90 - zenith
    vec3 direction{0.0f, 0.0f, 1.0f}; // unit vector towards the body
};

// (Filled in by the core module: solar position, moon, main light.)

} // namespace meridian
