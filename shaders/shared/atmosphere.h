// A physically based atmosphere: Rayleigh and Mie scattering and ozone absorption over a
// spherical planet, after S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", Eurographics Symposium on Rendering 2020 (EGSR). C++ and GLSL both
// compile this file (shaders/shared/common.h): the sky passes (shaders/sky_*.comp.glsl) and the
// CPU reference (src/render/atmosphere_reference.cpp) evaluate the same media, phase functions,
// look-up-table parameterizations and per-step integrals. docs/sky.md describes the model.
//
// Units: lengths in kilometres (the paper's and Bruneton's convention: the coefficients below are
// per km); positions are relative to the planet's centre, +Z up at the observer; radiance and
// irradiance in the frame's light unit (docs/sun-and-weather.md "Units"), the sun's irradiance at
// the top of the atmosphere being AtmosphereConstants::sunIrradiance.
#ifndef MERIDIAN_SHARED_ATMOSPHERE_H
#define MERIDIAN_SHARED_ATMOSPHERE_H

#include "common.h"
#include "render_math.h"

MERIDIAN_SHARED_BEGIN

// ---- GPU constants -------------------------------------------------------------------------
// The sky passes' uniform block (std140; vec4 / mat4 members only, byte offsets in comments).
struct AtmosphereConstants {
    vec4 radii;           //   0: x bottom radius, y top radius (km), z Mie g, w sun radius (rad)
    vec4 rayleighScatter; //  16: rgb sigma_s of Rayleigh at the ground (1/km); w scale height
    vec4 mieScatter;      //  32: rgb sigma_s of Mie at the ground (1/km); w scale height (km)
    vec4 mieExtinction;   //  48: rgb sigma_t of Mie at the ground (1/km); w ozone peak alt (km)
    vec4 ozoneAbsorption; //  64: rgb sigma_a of ozone at its peak (1/km); w ozone half width
    vec4 groundAlbedo;    //  80: rgb Lambertian albedo of the planet's surface; w unused
    vec4 sunIrradiance;   //  96: rgb the sun's irradiance at the top of the atmosphere; w unused
    vec4 sunDirection;    // 112: xyz unit world vector towards the sun (+Z up); w unused
    vec4 camera;          // 128: xyz camera position (m, world); w camera altitude (km)
    mat4 invViewProj;     // 144: clip -> world (aerial-perspective froxel rays)
    vec4 aerial;          // 208: x volume range (km), y slices, z 1: the volume holds this
                          //      frame's view (compose applies it); w unused
    vec4 cloud;           // 224: x cloud cover 0..1 (compose), yzw unused
    vec4 overcast;        // 240: rgb radiance of the overcast layer (compose); w unused
    vec4 skyFloor;        // 256: rgb the night-sky floor's radiance (compose); w unused
    vec4 moon;            // 272: xyz unit world vector towards the moon's centre (compose's disc,
                          //      its true position); w its angular radius (rad), 0: no disc
    vec4 moonRadiance;    // 288: rgb radiance of the moon's lit face at the top of the
                          //      atmosphere (compose); w unused
    vec4 view;            // 304: xyz the camera's unit view direction (aerial-perspective
                          //      slices); w the view depth (m) where the volume starts
};
SHARED_SIZE_CHECK(AtmosphereConstants, 320);

// The look-up tables' sizes (Hillaire 2020, section 5: transmittance 256 x 64, multiple
// scattering 32 x 32, sky view 192 x 108, aerial perspective 32 x 32 x 32).
SHARED_CONST int kTransmittanceLutWidth = 256;
SHARED_CONST int kTransmittanceLutHeight = 64;
SHARED_CONST int kMultiScatterLutSize = 32;
SHARED_CONST int kSkyViewLutWidth = 192;
SHARED_CONST int kSkyViewLutHeight = 108;
SHARED_CONST int kAerialLutSize = 32;

// Ray-march step counts of the GPU passes (the CPU reference takes many more).
SHARED_CONST int kTransmittanceSteps = 256;
SHARED_CONST int kMultiScatterSteps = 32;
SHARED_CONST int kMultiScatterDirections = 24; // per axis: 24 x 24 directions over the sphere
SHARED_CONST int kSkyViewSteps = 48;
// The ambient cube's quadrature over the upper hemisphere (zenith x azimuth cells).
SHARED_CONST int kSkyAmbientZenithCells = 32;
SHARED_CONST int kSkyAmbientAzimuthCells = 64;
// Midpoint steps per aerial-perspective slice (32 slices: 128 along each froxel column).
SHARED_CONST int kAerialStepsPerSlice = 4;

SHARED_FN float atmosphereClamp(float x, float lo, float hi) {
    return minF(maxF(x, lo), hi);
}

// ---- Media ---------------------------------------------------------------------------------
// Density profiles at altitude h (km) above the ground (Hillaire 2020, section 4 and table 1;
// Bruneton's "Precomputed Atmospheric Scattering: a New Implementation", 2017, for the ozone
// layer): Rayleigh and Mie fall off exponentially with their scale heights, ozone is a tent
// peaking at `ozonePeak` and reaching zero `ozoneHalfWidth` above and below.
SHARED_FN float atmosphereExpDensity(float h, float scaleHeight) {
    return exp(-maxF(h, 0.0) / scaleHeight);
}
SHARED_FN float atmosphereOzoneDensity(float h, float peak, float halfWidth) {
    return maxF(0.0, 1.0 - abs(h - peak) / halfWidth);
}

struct MediumSample {
    vec3 rayleighScatter; // sigma_s of the molecules (1/km)
    vec3 mieScatter;      // sigma_s of the aerosols (1/km)
    vec3 extinction;      // total sigma_t (1/km)
};

SHARED_FN MediumSample atmosphereMedium(AtmosphereConstants a, float h) {
    float rho_r = atmosphereExpDensity(h, a.rayleighScatter.w);
    float rho_m = atmosphereExpDensity(h, a.mieScatter.w);
    float rho_o = atmosphereOzoneDensity(h, a.mieExtinction.w, a.ozoneAbsorption.w);
    MediumSample m;
    m.rayleighScatter = vec3(a.rayleighScatter) * rho_r;
    m.mieScatter = vec3(a.mieScatter) * rho_m;
    m.extinction =
        m.rayleighScatter + vec3(a.mieExtinction) * rho_m + vec3(a.ozoneAbsorption) * rho_o;
    return m;
}

// Closed-form optical depth (per unit extinction coefficient) of each profile along a vertical
// ray from altitude h0 up to h1: the integrals of the profiles above, for the transmittance test.
SHARED_FN float atmosphereExpDepthVertical(float h0, float h1, float scaleHeight) {
    return scaleHeight * (exp(-h0 / scaleHeight) - exp(-h1 / scaleHeight));
}
SHARED_FN float atmosphereOzoneDepthVertical(float h0, float h1, float peak, float halfWidth) {
    // The tent's integral from -inf to h: a piecewise quadratic (its antiderivative).
    float lo = peak - halfWidth;
    float a0 = saturateF((h0 - lo) / (2.0 * halfWidth));
    float a1 = saturateF((h1 - lo) / (2.0 * halfWidth));
    // Antiderivative of the tent on [0, 1] scaled by 2 * halfWidth: 2 t^2 (t <= 1/2),
    // 1 - 2 (1 - t)^2 (t > 1/2), times halfWidth (the whole tent has area halfWidth).
    float f0 = a0 <= 0.5 ? 2.0 * a0 * a0 : 1.0 - 2.0 * (1.0 - a0) * (1.0 - a0);
    float f1 = a1 <= 0.5 ? 2.0 * a1 * a1 : 1.0 - 2.0 * (1.0 - a1) * (1.0 - a1);
    return halfWidth * (f1 - f0);
}

// ---- Phase functions -----------------------------------------------------------------------
// Rayleigh: 3 / (16 pi) (1 + cos^2). Mie: the Cornette-Shanks function (W. M. Cornette and
// J. G. Shanks, "Physically reasonable analytic expression for the single-scattering phase
// function", Applied Optics 31(16), 1992), as Hillaire 2020 uses; both integrate to 1 over the
// sphere.
SHARED_FN float atmospherePhaseRayleigh(float c) {
    return 3.0 / (16.0 * kSharedPi) * (1.0 + c * c);
}
SHARED_FN float atmospherePhaseMie(float c, float g) {
    float g2 = g * g;
    float k = 3.0 / (8.0 * kSharedPi) * (1.0 - g2) / (2.0 + g2);
    return k * (1.0 + c * c) / pow(maxF(1.0 + g2 - 2.0 * g * c, 1e-6), 1.5);
}
SHARED_CONST float kIsotropicPhase = 1.0 / (4.0 * kSharedPi);

// ---- Geometry ------------------------------------------------------------------------------
// Distance along a ray from radius r with cos(zenith) mu to the sphere of radius R, outward:
// the far intersection (r <= R). Bruneton 2017, DistanceToTopAtmosphereBoundary.
SHARED_FN float atmosphereDistanceToSphereOut(float r, float mu, float R) {
    float disc = r * r * (mu * mu - 1.0) + R * R;
    return maxF(-r * mu + sqrt(maxF(disc, 0.0)), 0.0);
}
// Whether the ray from radius r with cos(zenith) mu meets the ground sphere of radius Rb.
SHARED_FN bool atmosphereHitsGround(float r, float mu, float Rb) {
    return mu < 0.0 && r * r * (mu * mu - 1.0) + Rb * Rb >= 0.0;
}
// Distance to the ground (the near intersection); only meaningful when atmosphereHitsGround.
SHARED_FN float atmosphereDistanceToGround(float r, float mu, float Rb) {
    float disc = r * r * (mu * mu - 1.0) + Rb * Rb;
    return maxF(-r * mu - sqrt(maxF(disc, 0.0)), 0.0);
}
// The cosine of the horizon's zenith angle seen from radius r (rays below it meet the ground).
SHARED_FN float atmosphereHorizonMu(float r, float Rb) {
    return -sqrt(maxF(1.0 - (Rb * Rb) / (r * r), 0.0));
}
// Radius and cos(zenith) at distance t along the ray (r, mu).
SHARED_FN float atmosphereRadiusAt(float r, float mu, float t) {
    return sqrt(maxF(t * t + 2.0 * r * mu * t + r * r, 0.0));
}
SHARED_FN float atmosphereMuAt(float r, float mu, float t, float rt) {
    return (r * mu + t) / rt;
}

// Optical depth (sum over the media of sigma_t ds, per channel) from radius r along cos(zenith)
// mu to the top of the atmosphere, by the midpoint rule with n uniform steps: what the
// transmittance LUT stores as exp(-depth) (Hillaire 2020, section 5.1). n = 256 keeps the
// midpoint error below 0.01 % of the Rayleigh depth (step / scale height ~ 0.05).
SHARED_FN vec3 atmosphereOpticalDepth(AtmosphereConstants a, float r, float mu, int n) {
    float tMax = atmosphereDistanceToSphereOut(r, mu, a.radii.y);
    float dt = tMax / float(n);
    vec3 tau = vec3(0.0);
    for (int i = 0; i < n; ++i) {
        float t = (float(i) + 0.5) * dt;
        float h = atmosphereRadiusAt(r, mu, t) - a.radii.x;
        tau += atmosphereMedium(a, h).extinction * dt;
    }
    return tau;
}

// ---- Look-up-table parameterizations -------------------------------------------------------
// Texel coordinates such that the first and last texel centres map to exactly 0 and 1
// (Bruneton 2017, GetTextureCoordFromUnitRange and its inverse).
SHARED_FN float atmosphereUvFromUnit(float x, float size) {
    return 0.5 / size + x * (1.0 - 1.0 / size);
}
SHARED_FN float atmosphereUnitFromUv(float u, float size) {
    return (u - 0.5 / size) / (1.0 - 1.0 / size);
}

// Transmittance LUT (Bruneton 2017, section "Transmittance", GetTransmittanceTextureUvFromRMu):
// x_r = rho / H (rho the distance to the horizon, H its value at the top), x_mu the distance to
// the top of the atmosphere between its minimum (straight up) and maximum (along the horizon).
// Only rays that do not meet the ground are stored.
SHARED_FN vec2 atmosphereTransmittanceUv(AtmosphereConstants a, float r, float mu) {
    float Rb = a.radii.x;
    float Rt = a.radii.y;
    float H = sqrt(Rt * Rt - Rb * Rb);
    float rho = sqrt(maxF(r * r - Rb * Rb, 0.0));
    float d = atmosphereDistanceToSphereOut(r, mu, Rt);
    float dMin = Rt - r;
    float dMax = rho + H;
    float xMu = (d - dMin) / maxF(dMax - dMin, 1e-6);
    float xR = rho / H;
    return vec2(atmosphereUvFromUnit(saturateF(xMu), float(kTransmittanceLutWidth)),
                atmosphereUvFromUnit(saturateF(xR), float(kTransmittanceLutHeight)));
}
// The inverse, from unit coordinates (x_mu, x_r): returns (r, mu).
SHARED_FN vec2 atmosphereTransmittanceRMu(AtmosphereConstants a, float xMu, float xR) {
    float Rb = a.radii.x;
    float Rt = a.radii.y;
    float H = sqrt(Rt * Rt - Rb * Rb);
    float rho = H * xR;
    float r = sqrt(rho * rho + Rb * Rb);
    float dMin = Rt - r;
    float dMax = rho + H;
    float d = dMin + xMu * (dMax - dMin);
    float mu = d == 0.0 ? 1.0 : (H * H - rho * rho - d * d) / (2.0 * r * d);
    if (mu > 1.0) mu = 1.0;
    if (mu < -1.0) mu = -1.0;
    return vec2(r, mu);
}

// Multiple-scattering LUT (Hillaire 2020, section 5.5): u = cos(sun zenith) mapped from
// [-1, 1], v = altitude over the atmosphere's thickness.
SHARED_FN vec2 atmosphereMultiScatterUv(AtmosphereConstants a, float h, float muS) {
    float s = float(kMultiScatterLutSize);
    return vec2(atmosphereUvFromUnit(saturateF(muS * 0.5 + 0.5), s),
                atmosphereUvFromUnit(saturateF(h / (a.radii.y - a.radii.x)), s));
}

// The (altitude h in km, cos(sun zenith)) of the multiple-scattering texel at unit coordinates
// (x, y) (atmosphereUnitFromUv of its centre); the ground row is lifted by 1 m.
SHARED_FN vec2 atmosphereMultiScatterTexel(AtmosphereConstants a, float x, float y) {
    return vec2(maxF(y * (a.radii.y - a.radii.x), 0.001), x * 2.0 - 1.0);
}

// Sky-view LUT (Hillaire 2020, section 5.3, and his reference code): u is the azimuth from the
// sun, cos(phi) = 1 - 2 u^2 (more texels near the sun; the sky is symmetric about the sun's
// vertical plane, so phi covers [0, pi]); v = 0.5 is the horizon, the upper half covers the
// zenith angle theta in [0, theta_h] as theta = theta_h (1 - (1 - 2v)^2) (more texels near the
// horizon), the lower half the ground, theta = theta_h + beta (2v - 1)^2, beta = pi - theta_h.
// Returns the view direction's (cos theta, cos phi).
SHARED_FN vec2 atmosphereSkyViewDirection(AtmosphereConstants a, float r, float u, float v) {
    float Rb = a.radii.x;
    float vHorizon = sqrt(maxF(r * r - Rb * Rb, 0.0));
    float beta = acos(saturateF(vHorizon / r)); // angle from the nadir to the horizon
    float zenithHorizon = kSharedPi - beta;
    float theta;
    if (v < 0.5) {
        float c = 1.0 - 2.0 * v;
        theta = zenithHorizon * (1.0 - c * c);
    } else {
        float c = 2.0 * v - 1.0;
        theta = zenithHorizon + beta * c * c;
    }
    return vec2(cos(theta), 1.0 - 2.0 * u * u);
}
SHARED_FN vec2 atmosphereSkyViewUv(AtmosphereConstants a, float r, float cosTheta, float cosPhi) {
    float Rb = a.radii.x;
    float vHorizon = sqrt(maxF(r * r - Rb * Rb, 0.0));
    float beta = acos(saturateF(vHorizon / r));
    float zenithHorizon = kSharedPi - beta;
    float theta = acos(atmosphereClamp(cosTheta, -1.0, 1.0));
    float v;
    if (theta < zenithHorizon) {
        // theta = theta_h (1 - c^2) with c = 1 - 2v, inverted.
        float c = sqrt(saturateF(1.0 - theta / zenithHorizon));
        v = 0.5 * (1.0 - c);
    } else {
        float c = (theta - zenithHorizon) / maxF(beta, 1e-6);
        v = 0.5 + 0.5 * sqrt(saturateF(c));
    }
    float u = sqrt(saturateF(0.5 - 0.5 * cosPhi));
    return vec2(atmosphereUvFromUnit(u, float(kSkyViewLutWidth)),
                atmosphereUvFromUnit(v, float(kSkyViewLutHeight)));
}

// The unit view direction in the sky-view LUT's local frame (+Z up, the sun in the +X half of
// the XZ plane) for (cos theta, cos phi), and the sun's direction in it for cos(sun zenith).
SHARED_FN vec3 atmosphereLocalDirection(float cosTheta, float cosPhi) {
    float sinTheta = sqrt(maxF(1.0 - cosTheta * cosTheta, 0.0));
    float sinPhi = sqrt(maxF(1.0 - cosPhi * cosPhi, 0.0));
    return vec3(sinTheta * cosPhi, sinTheta * sinPhi, cosTheta);
}
SHARED_FN vec3 atmosphereLocalSun(float muS) {
    return vec3(sqrt(maxF(1.0 - muS * muS, 0.0)), 0.0, muS);
}
// A world direction d and the sun s (both unit, +Z up) as the LUT's (cos theta, cos phi).
SHARED_FN vec2 atmosphereViewAngles(vec3 d, vec3 s) {
    vec2 dh = vec2(d.x, d.y);
    vec2 sh = vec2(s.x, s.y);
    float ld = length(dh);
    float ls = length(sh);
    float cosPhi = (ld > 1e-5 && ls > 1e-5) ? dot(dh, sh) / (ld * ls) : 1.0;
    return vec2(d.z, atmosphereClamp(cosPhi, -1.0, 1.0));
}

// ---- Integration ---------------------------------------------------------------------------
// The in-scattering source at one point: single scattering of the sun (transmittance to the sun
// `sunT`, zero in the planet's shadow) with the Rayleigh and Mie phase functions for the
// scattering angle cosine `cosTheta`, plus the multiple scattering Psi_ms (Hillaire 2020,
// equation 11: the LUT value times the total scattering coefficient). Radiance per unit sun
// irradiance per km.
SHARED_FN vec3 atmosphereSource(MediumSample m, float cosTheta, float g, vec3 sunT, vec3 psiMs) {
    vec3 single = (m.rayleighScatter * atmospherePhaseRayleigh(cosTheta) +
                   m.mieScatter * atmospherePhaseMie(cosTheta, g)) *
                  sunT;
    return single + (m.rayleighScatter + m.mieScatter) * psiMs;
}
// Energy-conserving integral of a constant source S over a segment of length dt with extinction
// sigma_t (Hillaire, "Physically Based and Unified Volumetric Rendering in Frostbite", SIGGRAPH
// 2015): (S - S exp(-sigma_t dt)) / sigma_t, the limit S dt where sigma_t -> 0.
SHARED_FN vec3 atmosphereSegment(vec3 S, vec3 sigmaT, float dt) {
    vec3 T = exp(-sigmaT * dt);
    vec3 out_;
    out_.x = sigmaT.x > 1e-9 ? (S.x - S.x * T.x) / sigmaT.x : S.x * dt;
    out_.y = sigmaT.y > 1e-9 ? (S.y - S.y * T.y) / sigmaT.y : S.y * dt;
    out_.z = sigmaT.z > 1e-9 ? (S.z - S.z * T.z) / sigmaT.z : S.z * dt;
    return out_;
}
// The sample distribution of the ray marches: segment i of n over [0, tMax] is
// [tMax (i/n)^2, tMax ((i+1)/n)^2] (short steps near the observer, where the air is densest).
SHARED_FN float atmosphereStepT(float i, float n, float tMax) {
    float x = i / n;
    return tMax * x * x;
}

// Psi_ms from the paper's two integrals over the sphere (equations 7 to 9): the second-order
// radiance L2 and the transfer f_ms; the infinite series of orders sums to L2 / (1 - f_ms).
SHARED_FN vec3 atmosphereMultiScatterSum(vec3 l2, vec3 fms) {
    return l2 / max(vec3(1.0) - fms, vec3(1e-4));
}

// ---- The sun disc --------------------------------------------------------------------------
// Limb darkening after Hestroffer and Magnan, "Wavelength dependency of the Solar limb
// darkening", Astronomy and Astrophysics 333, 338-342 (1998): I(mu) / I(1) = mu^alpha per
// channel, mu the cosine of the angle at the sun's surface, alpha = (0.397, 0.503, 0.652) for
// R, G, B. The disc's mean of mu^alpha is 2 / (alpha + 2), so dividing by it keeps the disc's
// integral equal to the sun's irradiance. Returns the radiance factor relative to a uniform disc
// of the same irradiance, for a direction at angle `angle` from the sun's centre.
SHARED_FN vec3 atmosphereLimbDarkening(float angle, float sunRadius) {
    float x = saturateF(angle / sunRadius);
    float mu = sqrt(maxF(1.0 - x * x, 0.0));
    vec3 alpha = vec3(0.397, 0.503, 0.652);
    vec3 ld = pow(vec3(maxF(mu, 1e-4)), alpha);
    return ld * (alpha + vec3(2.0)) * vec3(0.5);
}
// Radiance of a uniform disc of angular radius `sunRadius` that gives irradiance 1.
SHARED_FN float atmosphereSunDiscRadiance(float sunRadius) {
    return 1.0 / (kSharedPi * sunRadius * sunRadius);
}

// ---- The aerial-perspective volume -----------------------------------------------------------
// Hillaire 2020, section 5.4: kAerialLutSize^3 froxels over the camera's frustum, the slices
// linear in view depth from `start` (the fog's range, whose air the froxel fog holds: docs/fog.md
// "Air") over `range` metres. Slice k holds the air from `start` to its far boundary
// start + (k + 1) range / slices, seen from `start`: rgb the in-scattered radiance, a the mean of
// the channels' transmittance (as Hillaire's, and the fog's, volume). What compose reads at view
// depth z: x the volume's w coordinate (slice k's texel centre at its far boundary), y the weight
// of what it fetched (before the first boundary a fraction of slice 0, so that the air grows
// from nothing at `start`).
SHARED_FN vec2 atmosphereAerialCoord(float z, float start, float range, float slices) {
    float s = (z - start) / (range / slices);
    float w = (maxF(s, 1.0) - 0.5) / slices;
    return vec2(minF(w, 1.0 - 0.5 / slices), saturateF(s));
}
// A surface's radiance c through the air beyond `start` (the fog's volume then carries it on).
SHARED_FN vec3 atmosphereAerialApply(vec3 c, vec4 froxel, float weight) {
    float T = 1.0 - weight * (1.0 - froxel.w);
    return c * T + vec3(froxel.x, froxel.y, froxel.z) * weight;
}

// ---- The moon's disc -----------------------------------------------------------------------
// The moon's mean angular radius seen from the Earth: asin(1737.4 km / 384400 km), its mean
// radius over its mean distance (the IAU's values).
SHARED_CONST float kMoonAngularRadius = 0.004520;
// 1 where the unit view direction d meets the moon's sunlit face, else 0: the moon a sphere of
// angular radius `radius` towards the unit vector m, lit from the unit direction s of the sun
// (seen from the Earth: from the moon it differs by under 0.2 degrees). At angle alpha from the
// disc's centre the near hemisphere's normal is n = e x - m sqrt(1 - x^2), with e the unit
// direction from m towards d across the sky and x = sin(alpha) / sin(radius); the point is lit
// when n.s > 0. Over the disc the lit area is (1 + cos i) / 2 with cos i = -m.s (i the phase
// angle, Meeus, "Astronomical Algorithms", chapter 48): the lit fraction the main light uses.
SHARED_FN float atmosphereMoonLit(vec3 d, vec3 m, vec3 s, float radius) {
    float c = dot(d, m);
    vec3 across = d - m * c; // its length is sin(alpha)
    float x = length(across) / sin(radius);
    if (c <= 0.0 || x >= 1.0) return 0.0;
    vec3 n = across / sin(radius) - m * sqrt(maxF(1.0 - x * x, 0.0));
    return dot(n, s) > 0.0 ? 1.0 : 0.0;
}
// The lit face is uniformly bright (the full moon shows almost no limb darkening): at the
// radiance atmosphereSunDiscRadiance(kMoonAngularRadius) x E its lit fraction k of the disc gives
// the irradiance k E, the moon's light of the main light.

MERIDIAN_SHARED_END

#ifndef __cplusplus
// ---- GLSL: the look-ups ----------------------------------------------------------------------
// Transmittance from radius r along cos(zenith) mu to the top; 0 where the ray meets the ground
// (the planet's shadow).
vec3 atmosphereSampleTransmittance(sampler2D lut, AtmosphereConstants a, float r, float mu) {
    if (atmosphereHitsGround(r, mu, a.radii.x)) return vec3(0.0);
    return textureLod(lut, atmosphereTransmittanceUv(a, r, mu), 0.0).rgb;
}
vec3 atmosphereSampleMultiScatter(sampler2D lut, AtmosphereConstants a, float h, float muS) {
    return textureLod(lut, atmosphereMultiScatterUv(a, h, muS), 0.0).rgb;
}
// Sky radiance per unit irradiance of the LUT's light along world direction d (unit, +Z up)
// for a light towards s, from the camera's radius r.
vec3 atmosphereSampleSkyView(sampler2D lut, AtmosphereConstants a, float r, vec3 d, vec3 s) {
    vec2 ang = atmosphereViewAngles(d, s);
    return textureLod(lut, atmosphereSkyViewUv(a, r, ang.x, ang.y), 0.0).rgb;
}
#endif

#endif
