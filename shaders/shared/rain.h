// GPU rain (docs/rain.md): the drop integrator (gravity, quadratic air drag on a drop of known
// mass, wind), the spawn hashing into the precomputed random buffer, the 3 x 3 cluster window
// around the camera, the top-down rain-occlusion test, the screen-space collision test, the
// splash fan, the camera-facing streak and its colour (the main light through the sun's shadow
// cascades, the sky). C++ and GLSL both compile this file
// (shaders/shared/common.h): the compute passes (shaders/rain_*.comp.glsl), both streak paths
// (rain_streak_*.vert.glsl, rain_streak.geom.glsl) and the CPU checks of tests/render/
// rain_test.cpp run these very functions.
#ifndef MERIDIAN_SHARED_RAIN_H
#define MERIDIAN_SHARED_RAIN_H

#include "common.h"
#include "render_math.h"
#include "shadow.h"
#include "sky.h"

MERIDIAN_SHARED_BEGIN

// ---- GPU data ------------------------------------------------------------------------------
// One drop or splash droplet (std430 storage buffer, 48 bytes; vec3 + scalar pack into 16).
//   position  world position (m)                          offset  0
//   mass      kg (a 1 mm radius drop is 4.19e-6 kg)                12
//   velocity  m/s, world axes                                      16
//   life      seconds left (splash droplets); 0 for rain drops     28
//   id        spawn key of the drop (unique per spawn); a splash  32
//             droplet keeps its parent's
//   flags     bit 0: splash droplet; bits 1..3: droplet 0..5       36
//   pad       unused                                               40
struct RainDrop {
    vec3 position;
    float mass;
    vec3 velocity;
    float life;
    uint id;
    uint flags;
    uint pad0;
    uint pad1;
};

// The rain passes' constant block (std140, a read-only storage buffer: docs/gfx.md). vec4 / ivec4 /
// mat4 members only, so that std140 and the C++ struct (glm) agree; byte offsets in the comments.
struct RainConstants {
    mat4 viewProj;        //   0: world -> clip of this frame (collision, streaks)
    vec4 camera;          //  64: xyz camera position (m); w: time step dt (s)
    vec4 forward;         //  80: xyz unit view direction; w: collision thickness (m)
    vec4 wind;            //  96: xyz wind (m/s); w: gravity (m/s^2)
    vec4 window;          // 112: xy south-west corner of the 3 x 3 cluster window (m);
                          //      z: cluster size (m); w: splash life (s)
    vec4 heights;         // 128: x window bottom z, y top z, z spawn slab low z, w slab high z
    ivec4 counts;         // 144: x drops per cluster segment, y spawns per cluster this frame,
                          //      z spawn key of the first spawn, w seed hash
    vec4 rainMap;         // 160: xy origin of the rain map (m), z texel size (m), w epsilon (m)
    ivec4 rainMapSize;    // 176: xy texels (0: no map), z random buffer mask, w frame index
    vec4 splash;          // 192: x up speed, y outward speed (m/s), z mass fraction, w lift (m)
    vec4 drops;           // 208: x min radius, y max radius (m); zw unused
    vec4 extent;          // 224: xy collision image size (pixels); zw draw target size (pixels)
    vec4 streak;          // 240: x drop width, y splash width (m), z exposure (s), w min length (m)
    vec4 lightDirection;  // 256: xyz unit vector towards the main light
    vec4 lightIrradiance; // 272: rgb main-light irradiance facing it
    vec4 sky[6];          // 288: ambient cube +X, -X, +Y, -Y, +Z, -Z (irradiance)
    vec4 fog;             // 384: x range, y depth curve, z slices, w 1 fog volume bound
    vec4 look;            // 400: x opacity, y sky weight, z light weight, w pixel angle (rad)
    mat4 cascade[4];      // 416: world -> (u, v, depth) of each main-light shadow cascade
    vec4 shadow;          // 672: x map size (texels), y depth bias, z 1 shadows on; w unused
};
SHARED_SIZE_CHECK(RainConstants, 688);

// Counters, statistics and indirect arguments, all in one storage buffer that the GPU alone
// writes (std430; uint offsets): the CPU never reads it to drive the simulation.
SHARED_CONST int kRainClusters = 9;
SHARED_CONST int kRainLiveBase = 0;       // live[side * 16 + cluster], 2 sides
SHARED_CONST int kRainStatsBase = 32;     // per-frame statistics (kRainStat*)
SHARED_CONST int kRainDispatchBase = 48;  // VkDispatchIndirectCommand of the next update
SHARED_CONST int kRainDrawInstBase = 52;  // 9 x VkDrawIndirectCommand (4 vertices, N instances)
SHARED_CONST int kRainDrawPointBase = 88; // 9 x VkDrawIndirectCommand (N points)
SHARED_CONST int kRainCounterWords = 124;

SHARED_CONST int kRainStatSpawned = 0;  // new drops appended
SHARED_CONST int kRainStatMasked = 1;   // spawns rejected by the rain-occlusion map
SHARED_CONST int kRainStatOverflow = 2; // drops or droplets lost to a full cluster segment
SHARED_CONST int kRainStatCollided = 3; // drops that hit the depth buffer
SHARED_CONST int kRainStatSplashes = 4; // splash droplets appended
SHARED_CONST int kRainStatCovered = 5;  // drops and droplets that went under cover (rain map)
SHARED_CONST int kRainStatLive = 6;     // live after the frame (sum of the clamped counts)
SHARED_CONST int kRainStatMaxCount = 7; // largest cluster count after the frame

SHARED_CONST uint kRainSplashFlag = 1u;
SHARED_CONST int kRainSplashCount = 6;

// ---- Physical constants --------------------------------------------------------------------
SHARED_CONST float kRainWaterDensity = 1000.0; // kg/m^3
SHARED_CONST float kRainAirDensity = 1.2;      // kg/m^3, sea level, 20 C
SHARED_CONST float kRainDragCoefficient = 0.5; // sphere at Re ~ 1e3 (drag crisis far above)

// ---- Hashing and random numbers ------------------------------------------------------------
// 32-bit integer hash (the "lowbias32" finalizer of C. Wellons' hash-prospector, 2020: two
// xor-shift-multiply rounds with full avalanche).
SHARED_FN uint rainHash(uint x) {
    x ^= x >> 16u;
    x *= 0x7feb352du;
    x ^= x >> 15u;
    x *= 0x846ca68bu;
    x ^= x >> 16u;
    return x;
}

// The two entries of the precomputed random buffer (size mask + 1, a power of two) that spawn
// key `key` combines: r = fract(R[a] + R[b]). The sum of a uniform variable and an independent
// one, modulo 1, is uniform again, and 2^16 x 2^16 pairs keep a 64K-entry buffer from repeating
// within a frame of a million spawns.
SHARED_FN uint rainRandomIndexA(uint key, uint seedHash, uint mask) {
    return rainHash(key ^ seedHash) & mask;
}
SHARED_FN uint rainRandomIndexB(uint key, uint seedHash, uint mask) {
    return rainHash(rainHash(key ^ seedHash) + 0x9e3779b9u) & mask;
}
SHARED_FN vec4 rainCombineRandom(vec4 a, vec4 b) {
    vec4 s = a + b;
    return s - floor(s);
}

// ---- Drops -----------------------------------------------------------------------------------
SHARED_FN float rainMassOfRadius(float radius) {
    return kRainWaterDensity * (4.0 / 3.0) * kSharedPi * radius * radius * radius;
}
SHARED_FN float rainRadiusOfMass(float mass) {
    return pow(mass * 3.0 / (4.0 * kSharedPi * kRainWaterDensity), 1.0 / 3.0);
}
// A new drop's radius from a uniform u: more small drops than large ones (u^2 ramp between the
// two radii, a crude Marshall-Palmer-like skew).
SHARED_FN float rainSpawnRadius(float u, float minRadius, float maxRadius) {
    return minRadius + (maxRadius - minRadius) * u * u;
}

// Quadratic drag (the drag equation F = 1/2 rho_air C_d A |v_r| v_r, with A = pi r^2 and the
// velocity v_r relative to the air) divided by the mass m = rho_w 4/3 pi r^3:
//     a_drag = -k |v_r| v_r,   k = 3 rho_air C_d / (8 rho_w r)   (1/m).
SHARED_FN float rainDragPerMass(float mass) {
    return 3.0 * kRainAirDensity * kRainDragCoefficient /
           (8.0 * kRainWaterDensity * rainRadiusOfMass(mass));
}
// Where gravity and drag balance in still air: v_t = sqrt(g / k). A 1 mm radius drop falls at
// 6.6 m/s (Gunn & Kinzer, J. Meteor. 6, 1949, measured 6.5 m/s for 2 mm diameter).
SHARED_FN float rainTerminalSpeed(float mass, float gravity) {
    return sqrt(gravity / rainDragPerMass(mass));
}

// One step of the integrator, semi-implicit (symplectic) Euler: the velocity first,
//     v' = v + dt (g - k |v - w| (v - w)),
// then the position with the new velocity, p' = p + dt v'. Stable for k |v| dt < 2, which the
// smallest droplet (r = 0.1 mm, k ~ 22 / m) keeps below dt = 1/60 s up to 5 m/s.
SHARED_FN vec3 rainStepVelocity(vec3 v, float mass, vec3 wind, float gravity, float dt) {
    vec3 rel = v - wind;
    float k = rainDragPerMass(mass);
    vec3 a = vec3(0.0, 0.0, -gravity) - k * length(rel) * rel;
    return v + a * dt;
}
SHARED_FN vec3 rainStepPosition(vec3 p, vec3 newVelocity, float dt) {
    return p + newVelocity * dt;
}

// ---- Clusters --------------------------------------------------------------------------------
// The 3 x 3 window of clusters: world-aligned squares of side `size`, the centre one holding the
// camera. Drops live in world space; a drop belongs to the cluster under it, and one that leaves
// the window (the camera moved on) dies.
SHARED_FN vec2 rainWindowOrigin(vec3 camera, float size) {
    return (floor(vec2(camera.x, camera.y) / size) - vec2(1.0, 1.0)) * size;
}
// Cluster 0..8 (row-major from the south-west) of a point, or -1 outside the window.
SHARED_FN int rainClusterOf(vec3 p, vec2 windowOrigin, float size) {
    vec2 c = floor((vec2(p.x, p.y) - windowOrigin) / size);
    if (c.x < 0.0 || c.y < 0.0 || c.x > 2.0 || c.y > 2.0) return -1;
    return int(c.y) * 3 + int(c.x);
}
SHARED_FN vec2 rainClusterCorner(int cluster, vec2 windowOrigin, float size) {
    return windowOrigin + vec2(float(cluster % 3), float(cluster / 3)) * size;
}

// ---- Rain occlusion --------------------------------------------------------------------------
// The rain map is the world's top-down height field (scene/heightfield.h buildRainOcclusion):
// the highest surface per texel. A point is under cover when it is below that surface by more
// than epsilon; nothing outside the map is covered. Nearest texel: roof edges stay sharp.
SHARED_FN ivec2 rainMapTexel(vec2 xy, vec2 origin, float texelSize) {
    vec2 t = floor((xy - origin) / texelSize);
    return ivec2(int(t.x), int(t.y));
}
SHARED_FN bool rainMapInside(ivec2 t, ivec2 size) {
    return t.x >= 0 && t.y >= 0 && t.x < size.x && t.y < size.y;
}
SHARED_FN bool rainCovered(float z, float occluderHeight, float epsilon) {
    return z < occluderHeight - epsilon;
}

// ---- Screen-space collision ------------------------------------------------------------------
// A drop collides when its step crossed the visible surface: before the step it was in front of
// the surface at its pixel (or off screen), after it is behind the surface at its new pixel by
// no more than the thickness. Distances are from the camera, in metres, as the G-buffer's
// position layer stores them (0: no geometry: never a collision).
SHARED_FN bool rainBehind(float dropDistance, float surfaceDistance, float thickness) {
    return surfaceDistance > 0.0 && dropDistance >= surfaceDistance &&
           dropDistance - surfaceDistance <= thickness;
}
SHARED_FN bool rainInFront(float dropDistance, float surfaceDistance) {
    return surfaceDistance <= 0.0 || dropDistance < surfaceDistance;
}

// The pixel of clip-space point `clip` in an image of `size` pixels, or (-1, -1) when it is
// behind the camera or off screen (Vulkan NDC: (-1, -1) is the top-left corner).
SHARED_FN ivec2 rainPixelOfClip(vec4 clip, vec2 size) {
    if (clip.w <= 1e-6) return ivec2(-1, -1);
    vec2 ndc = vec2(clip.x, clip.y) / clip.w;
    if (ndc.x < -1.0 || ndc.y < -1.0 || ndc.x >= 1.0 || ndc.y >= 1.0) return ivec2(-1, -1);
    vec2 px = floor((ndc * float(0.5) + vec2(0.5, 0.5)) * size);
    return ivec2(int(px.x), int(px.y));
}

// ---- Splashes --------------------------------------------------------------------------------
// The 6 droplets of a splash: a fan 60 degrees apart, turned by a hashed angle per parent,
// thrown up and out with hashed speeds. r is a hash of (parent id, droplet).
SHARED_FN float rainUnitFromHash(uint h) {
    return float(h >> 8u) / 16777216.0;
}
SHARED_FN vec3 rainSplashVelocity(uint parentId, int droplet, float upSpeed, float outSpeed) {
    float turn = rainUnitFromHash(rainHash(parentId ^ 0x5a17c3e1u));
    float r = rainUnitFromHash(rainHash(parentId * 6u + uint(droplet) + 0x2545f491u));
    float angle = 2.0 * kSharedPi * (float(droplet) + turn) / float(kRainSplashCount);
    float out_ = outSpeed * (0.6 + 0.4 * r);
    float up = upSpeed * (0.7 + 0.3 * (1.0 - r));
    return vec3(cos(angle) * out_, sin(angle) * out_, up);
}

// ---- Streaks ---------------------------------------------------------------------------------
// A drop is drawn as a camera-facing quad from its position back along its velocity over the
// exposure time (motion blur of a falling drop), at least `minLength` long, `width` wide, widened
// to at least one pixel (pixelAngle radians per pixel) with the opacity scaled down by the same
// factor so that the coverage (and so the brightness) does not change with distance.
// Corner 0, 1 at the tail, 2, 3 at the head, in triangle-strip order.
SHARED_FN vec3 rainStreakTail(vec3 head, vec3 velocity, float exposure, float minLength) {
    vec3 d = velocity * exposure;
    float len = length(d);
    if (len < 1e-6) return head - vec3(0.0, 0.0, minLength);
    if (len < minLength) d = d * (minLength / len);
    return head - d;
}
SHARED_FN float rainStreakWidth(float width, float distance, float pixelAngle) {
    return maxF(width, distance * pixelAngle);
}
SHARED_FN vec3 rainStreakCorner(vec3 head, vec3 tail, vec3 camera, float width, int corner) {
    vec3 axis = head - tail;
    vec3 mid = float(0.5) * (head + tail);
    vec3 side = cross(axis, camera - mid);
    float sl = length(side);
    side = sl > 1e-9 ? side / sl : vec3(1.0, 0.0, 0.0);
    vec3 base = corner < 2 ? tail : head;
    float s = (corner % 2 == 0) ? -0.5 : 0.5;
    return base + side * (s * width);
}

// Radiance of a drop seen along unit direction v (camera to drop): water refracts what is
// behind it, so the sky's radiance along v (E_sky(v) / pi, as compose shows the sky), plus the
// main light scattered forward through the drop with a Henyey-Greenstein lobe of g = 0.6
// (brightest looking towards the light: backlit rain). Weights from RainConstants::look.
SHARED_FN float rainPhase(float cosTheta) {
    float g = 0.6;
    float denom = maxF(1.0 + g * g - 2.0 * g * cosTheta, 1e-6);
    return (1.0 - g * g) / (4.0 * kSharedPi * denom * sqrt(denom));
}
SHARED_FN vec3 rainRadiance(vec3 v, vec3 toLight, vec3 lightIrradiance, vec3 skyAlongV,
                            float skyWeight, float lightWeight) {
    return skyWeight * skyAlongV / kSharedPi +
           lightWeight * rainPhase(dot(toLight, v)) * lightIrradiance;
}

// Both streak paths: corner 0..3 of drop d's quad, and its colour (rgb radiance before fog,
// a opacity).
SHARED_FN bool rainIsSplash(RainDrop d) {
    return (d.flags & kRainSplashFlag) != 0u;
}
SHARED_FN float rainNominalWidth(RainConstants c, RainDrop d) {
    return rainIsSplash(d) ? c.streak.y : c.streak.x;
}
SHARED_FN float rainDrawnWidth(RainConstants c, RainDrop d) {
    vec3 cam = vec3(c.camera.x, c.camera.y, c.camera.z);
    return rainStreakWidth(rainNominalWidth(c, d), distance(d.position, cam), c.look.w);
}
SHARED_FN vec3 rainDropCorner(RainConstants c, RainDrop d, int corner) {
    vec3 cam = vec3(c.camera.x, c.camera.y, c.camera.z);
    vec3 tail = rainStreakTail(d.position, d.velocity, c.streak.z, c.streak.w);
    return rainStreakCorner(d.position, tail, cam, rainDrawnWidth(c, d), corner);
}
// The main light's shadow at a drop, as the fog's lighting pass looks it up
// (shaders/fog_lighting.comp.glsl): the first cascade whose map holds p with a one-texel margin
// (a hardware 2 x 2 comparison tap reads one texel around the lookup), no normal offset (a drop
// is no surface; the shadow pass's depth bias keeps the casters' own faces lit). Returns
// (u, v, reference depth, cascade), cascade -1 where p is unshadowed: shadows off, or beyond
// the last cascade.
SHARED_FN vec4 rainShadowLookup(RainConstants c, vec3 p) {
    if (c.shadow.z < 0.5) return vec4(0.0, 0.0, 0.0, -1.0);
    for (int k = 0; k < kCascadeCount; ++k) {
        vec4 s = c.cascade[k] * vec4(p.x, p.y, p.z, 1.0);
        vec3 coord = vec3(s.x, s.y, s.z) / s.w;
        if (insideCascade(coord, 1.0, c.shadow.x))
            return vec4(coord.x, coord.y, coord.z - c.shadow.y, float(k));
    }
    return vec4(0.0, 0.0, 0.0, -1.0);
}

// sunVisibility: the fraction of the main light that reaches the drop (1 in the sun, 0 in a
// shadow; the streak shaders sample it once per drop with rainSunVisibility below).
SHARED_FN vec4 rainDropColour(RainConstants c, RainDrop d, float sunVisibility) {
    vec3 cam = vec3(c.camera.x, c.camera.y, c.camera.z);
    vec3 v = normalize(d.position - cam);
    vec3 sky = skyAmbientCube(
        v, vec3(c.sky[0].x, c.sky[0].y, c.sky[0].z), vec3(c.sky[1].x, c.sky[1].y, c.sky[1].z),
        vec3(c.sky[2].x, c.sky[2].y, c.sky[2].z), vec3(c.sky[3].x, c.sky[3].y, c.sky[3].z),
        vec3(c.sky[4].x, c.sky[4].y, c.sky[4].z), vec3(c.sky[5].x, c.sky[5].y, c.sky[5].z));
    vec3 l = vec3(c.lightDirection.x, c.lightDirection.y, c.lightDirection.z);
    vec3 e = vec3(c.lightIrradiance.x, c.lightIrradiance.y, c.lightIrradiance.z);
    vec3 radiance = rainRadiance(v, l, e * sunVisibility, sky, c.look.y, c.look.z);
    float opacity = c.look.x * rainNominalWidth(c, d) / rainDrawnWidth(c, d);
    return vec4(radiance.x, radiance.y, radiance.z, opacity);
}

MERIDIAN_SHARED_END

#ifndef __cplusplus
// GLSL only (a sampler parameter): the main light's visibility at p through the cascaded shadow
// maps bound as `maps` (render/rain_pass.cpp binds the always-lit UnshadowedMap when the frame has
// no shadows). Vertex and geometry shaders have no implicit derivatives: zero gradients read
// mip 0.
float rainSunVisibility(sampler2DArrayShadow maps, RainConstants c, vec3 p) {
    vec4 s = rainShadowLookup(c, p);
    if (s.w < 0.0) return 1.0;
    return textureGrad(maps, vec4(s.x, s.y, s.w, s.z), vec2(0.0), vec2(0.0));
}
#endif

#endif
