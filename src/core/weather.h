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
// A version-2 preset's curves are keyed by the sun's elevation in degrees instead ([-90, 90],
// `wraps` false): piecewise linear, held constant beyond the first and last keys.
template <typename T>
struct Curve {
    struct Key {
        double hour; // or the sun's elevation (degrees) when !wraps
        T value;
    };
    std::vector<Key> keys;
    bool wraps = true; // keyed by the hour (wraps at 24); false: by elevation, clamped

    // Value at `hour` (any finite value; wrapped into [0, 24)), or at an elevation when !wraps.
    // An empty curve gives T{}.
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
    float noise = 0.0f;       // 0..1
    float noiseScale = 16.0f; // metres
    vec3 wind{0.0f};          // metres per second, world axes
    vec3 extinction() const { return scattering + absorption; }
};

// The atmosphere the sky is computed from (docs/sky.md): Hillaire, "A Scalable and Production
// Ready Sky and Atmosphere Rendering Technique" (EGSR 2020), with the Earth of his table 1 as
// the default. The weather scales the aerosols and ozone; the molecules (Rayleigh) are fixed.
struct AtmosphereParams {
    vec3 groundAlbedo{0.3f}; // Lambertian albedo of the planet's surface seen from the sky
    float turbidity = 1.0f;  // multiplies the Mie (aerosol) density; 1 = the paper's Earth
    float ozone = 1.0f;      // multiplies the ozone density; 1 = the paper's Earth
    bool operator==(const AtmosphereParams&) const = default;
};

// An overcast layer (docs/sky.md "Clouds"): a fraction `cover` of the sky is cloud, which lets
// `transmittance` of the sun's direct light through and turns the rest of the light it
// receives into a uniform grey sky.
struct CloudState {
    float cover = 0.0f;          // 0 clear .. 1 overcast
    float transmittance = 0.12f; // direct sunlight through the cloud, 0..1
};

// Every weather value at one hour.
struct WeatherState {
    vec3 mainLightColour{1.0f};      // linear RGB tint
    float mainLightIntensity = 1.0f; // irradiance on a surface facing the light (clear noon ~3)
    AmbientCube sky;
    FogState fog;
    float rain = 0.0f;           // 0..1: 0 none, 1 downpour (drives the rain simulation's rate)
    float wetness = 0.0f;        // 0..1: how wet surfaces look (darker albedo, glossier, SSR)
    float exposureEv = 0.0f;     // exposure compensation in stops
    // Version 2 presets (keyed by the sun's elevation) are lit by the physically based sky
    // (docs/sky.md): the main light and the sky come from the atmosphere, and mainLightColour,
    // mainLightIntensity and sky above are unused. Version 1 presets keep their hand curves.
    bool physicalSky = false;
    AtmosphereParams atmosphere; // the sky's atmosphere (defaults: the paper's Earth)
    CloudState clouds;           // the overcast layer (default: none)
    // The main light's irradiance on a surface facing it: what a normalized-irradiance probe
    // value (docs/design.md) is multiplied by.
    vec3 mainLightIrradiance() const { return mainLightColour * mainLightIntensity; }
    float exposureMultiplier() const;
};

// Linear blend of two states (weather transitions): a at t = 0, b at t = 1.
WeatherState mix(const WeatherState& a, const WeatherState& b, float t);

struct WeatherPreset {
    // 1: curves over the clock hour with hand-made light and sky (tuned for one place and
    // season); 2: curves over the sun's elevation, light and sky from the atmosphere.
    int version = 1;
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

    // Version 2 only, each optional (empty: the defaults of AtmosphereParams / CloudState).
    ColourCurve groundAlbedo;       // "atmosphere.ground_albedo"
    ScalarCurve turbidity;          // "atmosphere.turbidity"
    ScalarCurve ozone;              // "atmosphere.ozone"
    ScalarCurve cloudCover;         // "clouds.cover"
    ScalarCurve cloudTransmittance; // "clouds.transmittance"
};

// All the values of a preset at an hour (wrapped into [0, 24)) with the sun at
// `sunElevationDeg`: a version-1 preset reads its curves at the hour, a version-2 preset at the
// elevation.
WeatherState evaluate(const WeatherPreset& preset, double hour, double sunElevationDeg);
// The same at a place: the sun's elevation there (core/sun.h solarPosition).
struct GeoLocation;
WeatherState evaluate(const WeatherPreset& preset, double hour, const GeoLocation& where);
// The same at the default harbour (GeoLocation{}), where the version-1 presets were tuned.
WeatherState evaluate(const WeatherPreset& preset, double hour);

// For a version-1 (clock-keyed) preset used far from where such presets were tuned (more than
// 15 degrees of latitude or 45 days from the harbour's 18 N on 21 June): a warning naming the
// preset, the place and why its light will be wrong; "" otherwise.
std::string clockKeyedWarning(const WeatherPreset& preset, const GeoLocation& where);

// A preset by name ("clear": dataPath("weather/clear.json")) or by path (anything ending in
// .json). Throws Error naming the file and the field for any problem (bad JSON, missing field,
// wrong type, hour outside [0, 24), keys not increasing, value out of range, unknown field).
WeatherPreset loadWeather(const std::string& nameOrPath);
// Parses preset JSON text; `source` names it in messages.
WeatherPreset parseWeather(const std::string& text, const std::string& source);

// Names of the presets shipped in data/weather, sorted.
std::vector<std::string> weatherPresetNames();

} // namespace meridian
