// Weather presets: how light colour and strength, sky, fog, rain and exposure change over the
// day. A preset is data (data/weather/NAME.json): curves of keyframes [hour, value], piecewise
// linear, wrapping at 24. The sun's path never depends on the weather (core/sun.h): a preset
// only scales and tints the main light. The file format, field by field with units, is in
// docs/sun-and-weather.md.
#pragma once

#include "core/math.h"

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace meridian {

// A curve over the hour of day. Keys are sorted by hour, strictly increasing, all in [0, 24);
// between the last key and the first the curve wraps through midnight. One key is a constant.
template <typename T>
struct Curve {
    struct Key {
        double hour;
        T value;
    };
    std::vector<Key> keys;

    // Value at `hour` (any finite value; wrapped into [0, 24)). An empty curve gives T{}.
    T evaluate(double hour) const;
};
using ScalarCurve = Curve<float>;
using ColourCurve = Curve<vec3>;

extern template struct Curve<float>;
extern template struct Curve<vec3>;

// The 6 faces of an ambient cube, in this order.
enum AmbientFace { kPosX = 0, kNegX, kPosY, kNegY, kPosZ, kNegZ };

// Sky light as an ambient cube: the irradiance (main-light units) that the sky and its bounce
// give a surface facing each axis direction (+X east, -X, +Y north, -Y, +Z up, -Z down).
struct AmbientCube {
    std::array<vec3, 6> faces{};
    // Irradiance for a unit normal: the faces weighted by the squared normal components
    // (the "ambient cube" of Mitchell, McTaggart & Green, "Shading in Valve's Source Engine",
    // SIGGRAPH 2006), so that an axis-aligned normal gets exactly its face.
    vec3 evaluate(vec3 normal) const;
};

// Participating medium of the fog at one hour. Extinction at height z (metres, world +Z):
// (scattering + absorption) * exp(-heightFalloff * max(z, 0)).
struct FogState {
    vec3 scattering{0.0f};      // σs per metre at z <= 0, linear RGB
    vec3 absorption{0.0f};      // σa per metre at z <= 0
    float heightFalloff = 0.0f; // per metre; 0 = homogeneous
    float anisotropy = 0.0f;    // Henyey-Greenstein g in (-1, 1); > 0 scatters forward
    // Optional in a preset (defaults here): the density is modulated by a noise field of
    // relative amplitude `noise` (0 = smooth) and feature size `noiseScale`, carried by `wind`.
    float noise = 0.0f;        // 0..1
    float noiseScale = 16.0f;  // metres
    vec3 wind{0.0f};           // metres per second, world axes
    vec3 extinction() const { return scattering + absorption; }
};

// Every weather value at one hour.
struct WeatherState {
    vec3 mainLightColour{1.0f};      // linear RGB tint
    float mainLightIntensity = 1.0f; // irradiance on a surface facing the light (clear noon ~3)
    AmbientCube sky;
    FogState fog;
    float rain = 0.0f;       // 0..1: 0 none, 1 downpour (drives the rain simulation's rate)
    float wetness = 0.0f;    // 0..1: how wet surfaces look (darker albedo, glossier, SSR)
    float exposureEv = 0.0f; // exposure compensation in stops
    // The main light's irradiance on a surface facing it: what a normalized-irradiance probe
    // value (docs/design.md) is multiplied by.
    vec3 mainLightIrradiance() const { return mainLightColour * mainLightIntensity; }
    float exposureMultiplier() const;
};

// Linear blend of two states (weather transitions): a at t = 0, b at t = 1.
WeatherState mix(const WeatherState& a, const WeatherState& b, float t);

struct WeatherPreset {
    std::string name;        // the file's "name"
    std::string description; // the file's "description" ("" if none)
    std::string source;      // where it was loaded from, for messages

    ColourCurve mainLightColour;
    ScalarCurve mainLightIntensity;
    std::array<ColourCurve, 6> sky; // AmbientFace order (up/horizon/ground already expanded)

    // Fog: either density/colour/albedo (fogFromCoefficients false) or scattering/absorption.
    bool fogFromCoefficients = false;
    ScalarCurve fogDensity;    // extinction per metre
    ColourCurve fogColour;     // 0..1 per channel
    ScalarCurve fogAlbedo;     // 0..1
    ColourCurve fogScattering; // per metre
    ColourCurve fogAbsorption; // per metre
    ScalarCurve fogHeightFalloff;
    ScalarCurve fogAnisotropy;
    ScalarCurve fogNoise;      // optional ("fog.noise"); empty = 0
    ScalarCurve fogNoiseScale; // optional ("fog.noise_scale"); empty = 16 m
    ColourCurve fogWind;       // optional ("fog.wind", [x, y, z] m/s); empty = still air

    ScalarCurve rain;
    ScalarCurve wetness;
    ScalarCurve exposureEv;
};

// All the values of a preset at an hour (wrapped into [0, 24)).
WeatherState evaluate(const WeatherPreset& preset, double hour);

// A preset by name ("clear": dataPath("weather/clear.json")) or by path (anything ending in
// .json). Throws Error naming the file and the field for any problem (bad JSON, missing field,
// wrong type, hour outside [0, 24), keys not increasing, value out of range, unknown field).
WeatherPreset loadWeather(const std::string& nameOrPath);
// Parses preset JSON text; `source` names it in messages.
WeatherPreset parseWeather(const std::string& text, const std::string& source);

// Names of the presets shipped in data/weather, sorted.
std::vector<std::string> weatherPresetNames();

} // namespace meridian
