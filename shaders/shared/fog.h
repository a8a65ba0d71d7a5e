// Volumetric fog: the froxel volume's depth distribution, the medium's density, the
// Henyey-Greenstein phase function, the energy-conserving per-slice integral and the apply
// function. C++ and GLSL both compile this file (shaders/shared/common.h): the fog passes
// (shaders/fog_*.comp.glsl), compose, transparent surfaces and particles call these functions,
// and the tests check the same functions on the CPU. docs/fog.md describes the technique.
#ifndef MERIDIAN_SHARED_FOG_H
#define MERIDIAN_SHARED_FOG_H

#include "atmosphere.h"
#include "common.h"
#include "render_math.h"

MERIDIAN_SHARED_BEGIN

// ---- GPU constants -------------------------------------------------------------------------
// The fog passes' uniform block (std140). Members are vec4 / ivec4 / mat4 only, so that std140
// and the C++ struct (glm) agree without padding rules; byte offsets in the comments.
struct FogConstants {
    mat4 invViewProj;     //   0: clip -> world of this frame (froxel rays)
    mat4 prevViewProj;    //  64: world -> clip of the previous frame (temporal reprojection)
    vec4 camera;          // 128: xyz camera position (m); w: range R (m)
    vec4 forward;         // 144: xyz unit view direction; w: depth-curve constant n (m)
    vec4 prevCamera;      // 160: xyz previous camera position; w: 1 when the history is valid
    vec4 prevForward;     // 176: xyz previous view direction; w: history weight 0..1
    ivec4 grid;           // 192: xyz froxel counts (x, y, slices); w: frame index
    vec4 scattering;      // 208: rgb sigma_s at z <= 0 (1/m); w: height falloff (1/m)
    vec4 absorption;      // 224: rgb sigma_a at z <= 0 (1/m); w: Henyey-Greenstein g
    vec4 noise;           // 240: x amplitude 0..1; y frequency (1/m); z jitter 0..1; w unused
    vec4 windOffset;      // 256: xyz how far the wind has moved the noise (m); w unused
    vec4 lightDirection;  // 272: xyz unit vector towards the main light; w: 1 shadows on
    vec4 lightIrradiance; // 288: rgb main-light irradiance facing it; w unused
    vec4 ambient;         // 304: rgb sky radiance for isotropic in-scattering; w unused
    mat4 cascade[4];      // 320: world -> (u, v, depth) of each shadow cascade
    vec4 shadow;          // 576: x map size (texels); y depth bias; zw unused
    ivec4 counts;         // 592: x punctual lights; y fog boxes; zw unused
    // The atmosphere's air in the same medium (aerial perspective, docs/fog.md "Air"), from the
    // physically based sky's constants (shaders/shared/atmosphere.h) in metres; all 0: no air.
    vec4 airRayleigh;   // 608: rgb Rayleigh sigma_s at the sea (1/m); w its scale height (m)
    vec4 airMie;        // 624: rgb Mie sigma_s at the sea (1/m); w its scale height (m)
    vec4 airExtinction; // 640: rgb Mie sigma_t at the sea (1/m); w Mie g (Cornette-Shanks)
    vec4 airAbsorption; // 656: rgb ozone sigma_a at the camera's altitude (1/m); w unused
    // The air's multiply-scattered light from the sky pass's multiple-scattering LUT (Hillaire
    // 2020, equation 11; docs/fog.md "Air"): Psi_ms(h, mu_s) of each light times its irradiance.
    vec4 airSun;     // 672: xyz unit vector towards the sun (true); w 1: the LUT is bound
    vec4 airSunMs;   // 688: rgb sun irradiance at the top x (1 - cloud cover); w bottom radius
    vec4 airNight;   // 704: xyz unit vector towards the night light; w top radius (km)
    vec4 airNightMs; // 720: rgb night light's irradiance at the top x (1 - cover); w unused
    vec4 airSkyMs;   // 736: rgb isotropic radiance: cover x overcast + night-sky floor
};
SHARED_SIZE_CHECK(FogConstants, 752);

// A point or spot light as the lighting pass reads it (std430 storage buffer, 64 bytes).
struct FogLight {
    vec4 positionRange; // xyz position (m); w: range (m), <= 0 infinite
    vec4 intensity;     // rgb irradiance at 1 m facing the light; w: 0 point, 1 spot
    vec4 spotDirection; // xyz unit direction the spot shines along; w: cos(outer cone angle)
    vec4 spotParams;    // x: cos(inner cone angle); yzw unused
};

// A local fog box (std430, 32 bytes): extra density inside an axis-aligned box.
struct FogBox {
    vec4 lo; // xyz minimum corner (m); w: density, in units of the weather's sea-level medium
    vec4 hi; // xyz maximum corner (m); w: edge width (m) over which the density fades in
};

// ---- Froxel depth distribution -------------------------------------------------------------
// Slice boundaries are spaced exponentially in view depth: with t in [0, 1] the normalized
// slice coordinate (t = k / N for boundary k of N slices),
//
//     z(t) = n * ((1 + R / n)^t - 1),        t(z) = ln(1 + z / n) / ln(1 + R / n),
//
// R the range and n the depth-curve constant. z(0) = 0 at the camera and z(1) = R; close to the
// camera the slices are about n ln(1 + R / n) / N thick, far away they grow in proportion to
// z + n (a constant ratio, like the projection's own resolution). n = 4 m and R = 100 m give
// 0.21 m first and 5.2 m last slices for N = 64.
SHARED_FN float fogSliceDepth(float t, float range, float curve) {
    return curve * (pow(1.0 + range / curve, t) - 1.0);
}
SHARED_FN float fogSliceCoord(float viewDepth, float range, float curve) {
    return log(1.0 + maxF(viewDepth, 0.0) / curve) / log(1.0 + range / curve);
}

// The world-space direction of the ray through normalized screen position uv (0..1, y down as
// in the framebuffer) of a camera at `camera` whose inverse view-projection is `invViewProj`.
SHARED_FN vec3 fogRayDirection(mat4 invViewProj, vec3 camera, vec2 uv) {
    vec4 p = invViewProj * vec4(uv.x * 2.0 - 1.0, uv.y * 2.0 - 1.0, 1.0, 1.0);
    return normalize(vec3(p.x, p.y, p.z) / p.w - camera);
}

// The point at view depth `viewDepth` (along `forward`) on the ray `dir` from the camera.
SHARED_FN vec3 fogPointAtDepth(vec3 camera, vec3 forward, vec3 dir, float viewDepth) {
    return camera + dir * (viewDepth / dot(dir, forward));
}

// The normalized screen position of froxel column (x, y) of a grid of (w, h): its centre.
SHARED_FN vec2 fogFroxelUv(ivec3 id, ivec3 grid) {
    return vec2((float(id.x) + 0.5) / float(grid.x), (float(id.y) + 0.5) / float(grid.y));
}

// View depth of world point p: its distance along the view direction.
SHARED_FN float fogViewDepth(vec3 p, vec3 camera, vec3 forward) {
    return dot(p - camera, forward);
}

// ---- Medium --------------------------------------------------------------------------------
// Integer hash (the multiply-xor constants of Teschner et al., "Optimized Spatial Hashing for
// Collision Detection of Deformable Objects", VMV 2003, followed by a MurmurHash2 finalizer).
SHARED_FN uint fogHash(uint x, uint y, uint z) {
    uint h = (x * 73856093u) ^ (y * 19349663u) ^ (z * 83492791u);
    h ^= h >> 13u;
    h *= 0x5bd1e995u;
    h ^= h >> 15u;
    return h;
}

SHARED_FN float fogLattice(ivec3 c) {
    return float(fogHash(uint(c.x), uint(c.y), uint(c.z)) & 0xffffffu) / 16777216.0;
}

SHARED_FN float fogFade(float f) {
    return f * f * (3.0 - 2.0 * f);
}

// Value noise in [0, 1): trilinear blend of hashed lattice values with smoothstep weights.
SHARED_FN float fogValueNoise(vec3 p) {
    vec3 fl = floor(p);
    ivec3 c = ivec3(fl);
    vec3 f = p - fl;
    float ux = fogFade(f.x);
    float uy = fogFade(f.y);
    float uz = fogFade(f.z);
    float v000 = fogLattice(c);
    float v100 = fogLattice(c + ivec3(1, 0, 0));
    float v010 = fogLattice(c + ivec3(0, 1, 0));
    float v110 = fogLattice(c + ivec3(1, 1, 0));
    float v001 = fogLattice(c + ivec3(0, 0, 1));
    float v101 = fogLattice(c + ivec3(1, 0, 1));
    float v011 = fogLattice(c + ivec3(0, 1, 1));
    float v111 = fogLattice(c + ivec3(1, 1, 1));
    float x00 = v000 + (v100 - v000) * ux;
    float x10 = v010 + (v110 - v010) * ux;
    float x01 = v001 + (v101 - v001) * ux;
    float x11 = v011 + (v111 - v011) * ux;
    float y0 = x00 + (x10 - x00) * uy;
    float y1 = x01 + (x11 - x01) * uy;
    return y0 + (y1 - y0) * uz;
}

// Three octaves of value noise (fractional Brownian motion), normalized to [0, 1).
SHARED_FN float fogFbm(vec3 p) {
    float n = 0.5 * fogValueNoise(p);
    n += 0.25 * fogValueNoise(p * float(2.03) + vec3(17.1, 3.7, 9.2));
    n += 0.125 * fogValueNoise(p * float(4.01) + vec3(5.3, 21.9, 13.4));
    return n / 0.875;
}

// The medium's density at world point p, as a multiple of the weather's sea-level medium:
// height fog exp(-falloff * max(z, 0)) (docs/sun-and-weather.md, fog.height_falloff) times
// max(1 + amplitude (2 fbm - 1), 0), the noise field carried along by the wind. The noise has
// mean ~1, so the weather's coefficients stay the mean density; amplitude 0 is no noise.
SHARED_FN float fogHeightDensity(float z, float falloff) {
    return exp(-falloff * maxF(z, 0.0));
}
SHARED_FN float fogNoiseFactor(vec3 p, float amplitude, float frequency, vec3 windOffset) {
    if (amplitude <= 0.0) return 1.0;
    float n = fogFbm((p - windOffset) * frequency);
    return maxF(1.0 + amplitude * (2.0 * n - 1.0), 0.0);
}
SHARED_FN float fogDensity(vec3 p, float falloff, float amplitude, float frequency,
                           vec3 windOffset) {
    return fogHeightDensity(p.z, falloff) * fogNoiseFactor(p, amplitude, frequency, windOffset);
}

// A local fog box's extra density at p: `density` inside, fading in over `edge` metres from the
// box's faces (a hard box for edge <= 0), nothing outside.
SHARED_FN float fogBoxDensity(vec3 p, vec3 lo, vec3 hi, float density, float edge) {
    float d = minF(minF(minF(p.x - lo.x, hi.x - p.x), minF(p.y - lo.y, hi.y - p.y)),
                   minF(p.z - lo.z, hi.z - p.z));
    if (d < 0.0) return 0.0;
    if (edge <= 0.0) return density;
    return density * smoothStepF(0.0, edge, d);
}

// ---- Air -----------------------------------------------------------------------------------
// The atmosphere's molecules and aerosols at world point p (z metres above the sea), the same
// exponential profiles as atmosphereMedium (Hillaire 2020, table 1) in metres; ozone, which is
// zero below 10 km, is taken at the camera's altitude over the whole volume.
SHARED_FN MediumSample fogAirMedium(vec4 rayleigh, vec4 mie, vec4 mieExtinction, vec4 ozone,
                                    vec3 p) {
    float rhoR = atmosphereExpDensity(p.z, maxF(rayleigh.w, 1.0));
    float rhoM = atmosphereExpDensity(p.z, maxF(mie.w, 1.0));
    MediumSample m;
    m.rayleighScatter = vec3(rayleigh.x, rayleigh.y, rayleigh.z) * rhoR;
    m.mieScatter = vec3(mie.x, mie.y, mie.z) * rhoM;
    m.extinction = m.rayleighScatter +
                   vec3(mieExtinction.x, mieExtinction.y, mieExtinction.z) * rhoM +
                   vec3(ozone.x, ozone.y, ozone.z);
    return m;
}
// What the air scatters towards the camera per metre: single scattering of the main light
// (irradiance `light`, already through the atmosphere's transmittance and the shadow map) with
// the Rayleigh and Mie phase functions, plus the light that arrives already scattered, `ms`,
// scattered isotropically: Hillaire's sigma_s Psi_ms E (equation 11), Psi_ms from the sky pass's
// multiple-scattering LUT (fog_lighting.comp.glsl airMultiScatter); without the LUT (the fog
// pass alone, no sky pass) the sky's mean radiance the fog is lit by. cosTheta = dot(l, v) as
// for fogPhaseHG.
SHARED_FN vec3 fogAirSource(MediumSample m, float cosTheta, float g, vec3 light, vec3 ms) {
    return (m.rayleighScatter * atmospherePhaseRayleigh(cosTheta) +
            m.mieScatter * atmospherePhaseMie(cosTheta, g)) *
               light +
           (m.rayleighScatter + m.mieScatter) * ms;
}
// ---- Phase function ------------------------------------------------------------------------
// Henyey-Greenstein, normalized over the sphere (its integral over all directions is 1):
//     p(cos theta) = (1 - g^2) / (4 pi (1 + g^2 - 2 g cos theta)^(3/2))
// (Henyey & Greenstein, Astrophysical Journal 93, 1941). theta is the angle between the light's
// direction of travel and the scattered direction; for light arriving from unit direction l
// (towards the light) and seen along the view ray v (camera to point), cos theta = dot(l, v):
// g > 0 brightens the fog looking towards the light.
SHARED_FN float fogPhaseHG(float cosTheta, float g) {
    float g2 = g * g;
    float denom = maxF(1.0 + g2 - 2.0 * g * cosTheta, 1e-6);
    return (1.0 - g2) / (4.0 * kSharedPi * denom * sqrt(denom));
}

// ---- Punctual lights ------------------------------------------------------------------------
// Irradiance that a point or spot light gives a point p of the medium, facing the light:
// intensity / d^2 (d clamped to kFogMinLightDistance so a froxel around the light stays finite),
// times the range window (1 - (d / range)^4)^2 and, for a spot, the square of the linear cone
// ramp between cos(outer) and cos(inner) (the falloffs KHR_lights_punctual recommends).
SHARED_CONST float kFogMinLightDistance = 0.5;
SHARED_FN vec3 fogPunctualIrradiance(vec3 p, vec4 positionRange, vec4 intensity, vec4 spotDirection,
                                     vec4 spotParams) {
    vec3 d = vec3(positionRange.x, positionRange.y, positionRange.z) - p;
    float dist2 = dot(d, d);
    float clamped2 = maxF(dist2, kFogMinLightDistance * kFogMinLightDistance);
    float attenuation = 1.0 / clamped2;
    float range = positionRange.w;
    if (range > 0.0) {
        float r2 = dist2 / (range * range);
        float window = saturateF(1.0 - r2 * r2);
        attenuation *= window * window;
    }
    if (intensity.w > 0.5) {
        vec3 l = d / sqrt(maxF(dist2, 1e-8));
        float cd = -dot(l, vec3(spotDirection.x, spotDirection.y, spotDirection.z));
        float ramp = saturateF((cd - spotDirection.w) / maxF(spotParams.x - spotDirection.w, 1e-3));
        attenuation *= ramp * ramp;
    }
    return vec3(intensity.x, intensity.y, intensity.z) * attenuation;
}

// ---- Per-slice integration -----------------------------------------------------------------
// Over a slice of length len (metres along the ray) with constant extinction sigma_t and source
// S = sigma_s * L_in (in-scattered radiance per metre), the light that reaches the slice's near
// end is (Hillaire, "Physically Based and Unified Volumetric Rendering in Frostbite", SIGGRAPH
// 2015 course, "energy-conserving integration"):
//     integral_0^len S exp(-sigma_t x) dx = (S - S exp(-sigma_t len)) / sigma_t,
// and its transmittance is exp(-sigma_t len). Accumulated front to back (scattering += T * that;
// T *= exp(-sigma_t len)), a homogeneous medium gives exactly (sigma_s / sigma_t) L_in
// (1 - exp(-sigma_t d)) and exp(-sigma_t d) at distance d, whatever the slice count. For
// sigma_t len -> 0 the integral tends to S len (the series keeps it exact where the quotient
// would cancel).
SHARED_FN float fogSliceIntegral(float source, float sigmaT, float len) {
    float tau = sigmaT * len;
    if (tau < 1e-4) return source * len * (1.0 - 0.5 * tau);
    return (source - source * exp(-tau)) / sigmaT;
}
SHARED_FN vec3 fogSliceIntegral3(vec3 source, vec3 sigmaT, float len) {
    return vec3(fogSliceIntegral(source.x, sigmaT.x, len),
                fogSliceIntegral(source.y, sigmaT.y, len),
                fogSliceIntegral(source.z, sigmaT.z, len));
}
SHARED_FN vec3 fogSliceTransmittance3(vec3 sigmaT, float len) {
    return vec3(exp(-sigmaT.x * len), exp(-sigmaT.y * len), exp(-sigmaT.z * len));
}

// The integrated volume stores one transmittance per froxel (the alpha channel, so that apply is
// one RGBA fetch): the mean of the three channels' transmittances. It is exact for grey
// extinction, which every density/colour/albedo preset has (sigma_t = density).
SHARED_FN float fogStoredTransmittance(vec3 t) {
    return (t.x + t.y + t.z) / 3.0;
}

// The sky seen through the volume must not count the air of the range twice: the sky-view LUT
// is marched from the camera, so its radiance `sky` already holds the air over the first
// `dist` metres, S_a + T_a L_beyond. Given that air as a uniform medium at the camera (source
// S per metre, extinction sigma_t, the closed form of fogSliceIntegral3), this returns
// L_beyond = (sky - S_a) / T_a, the sky from the end of the range on, which the volume's own
// in-scattering and transmittance then carry to the camera.
SHARED_FN vec3 fogSkyBeyondRange(vec3 sky, vec3 source, vec3 sigmaT, float dist) {
    vec3 s = fogSliceIntegral3(source, sigmaT, dist);
    vec3 t = fogSliceTransmittance3(sigmaT, dist);
    return vec3(maxF(sky.x - s.x, 0.0) / t.x, maxF(sky.y - s.y, 0.0) / t.y,
                maxF(sky.z - s.z, 0.0) / t.z);
}

// ---- Apply ---------------------------------------------------------------------------------
// Where a pixel at normalized screen position uv and view depth z reads the integrated volume
// (sampler coordinates, linear filter, clamp to edge). Slice k of N holds the fog between the
// camera and its far boundary t = (k + 1) / N, so the coordinate is t(z) - 0.5 / N; beyond the
// range (and for the sky) the last slice is read.
SHARED_FN vec3 fogVolumeCoord(vec2 uv, float viewDepth, float range, float curve, float slices) {
    return vec3(uv.x, uv.y, fogSliceCoord(viewDepth, range, curve) - 0.5 / slices);
}

// The one fetch of the integrated volume (rgb: in-scattered radiance, a: transmittance) and one
// lerp-like blend: what reaches the camera from a surface of radiance `colour` behind the fog.
// Opaque pixels (compose), transparent surfaces and particles all use this.
SHARED_FN vec3 fogApply(vec3 colour, vec4 froxel) {
    return colour * froxel.w + vec3(froxel.x, froxel.y, froxel.z);
}

MERIDIAN_SHARED_END

#endif
