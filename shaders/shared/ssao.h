// Screen-space ambient occlusion: the constants and the formulas the SSAO shaders
// (shaders/ssao_*.comp.glsl) and the CPU side (src/render/ssao_pass.cpp, the tests and the
// Embree reference in src/reference/ssao_reference.cpp) share. C++ and GLSL both compile this file
// (shaders/shared/common.h); docs/ssao.md describes the technique.
//
// The quantity estimated is the cosine-weighted visibility within a radius r:
//
//     AO(p, n) = 1/pi * integral over the hemisphere of n of V_r(p, w) (n.w) dw
//
// where V_r is 1 when the segment p + w t, t in (0, r], hits nothing. A flat plane gives 1, the
// floor of a 90 degree corner at distance d from the wall gives cornerAo(d / r) below. The
// sampling follows Scalable Ambient Obscurance (McGuire, Mara, Luebke, HPG 2012): taps on a
// spiral over a disc, the spiral rotated per pixel by a hash of the pixel and, here, by 0, 120 and
// 240 degrees on successive frames (the rotation the shipped renderer accumulated over time);
// a disc point maps to a cosine-distributed direction (Malley's method: a uniform point of the
// unit disc lifted onto the hemisphere), which is then tested by a short march in screen space.
#ifndef MERIDIAN_SHARED_SSAO_H
#define MERIDIAN_SHARED_SSAO_H

#include "common.h"
#include "render_math.h"

MERIDIAN_SHARED_BEGIN

// Uniform block of the SSAO passes (std140; vec4 / mat4 members only, offsets in bytes).
struct SsaoConstants {
    mat4 viewProj;     //   0: world -> clip, this frame
    mat4 prevViewProj; //  64: world -> clip, the previous frame (history reprojection)
    vec4 camera;       // 128: xyz camera position; w: 1 when the history may be used
    vec4 prevCamera;   // 144: xyz previous camera position
    vec4 params;       // 160: x radius (m), y thickness (m), z spiral turns, w frame rotation (rad)
    vec4 sampling;     // 176: x taps, y steps per tap, z step jitter 0..1 of this frame, w history max
    ivec4 size;        // 192: xy full-resolution extent, zw work extent (full or half)
    vec4 blur;         // 208: x blur radius (work texels), y plane tolerance, z normal power, w scale
};
SHARED_SIZE_CHECK(SsaoConstants, 224);

SHARED_CONST float kSsaoTwoPi = 6.28318530717958647692;

// The kernel rotation of frame `frame`: 0, 120 and 240 degrees in turn.
SHARED_FN float ssaoFrameRotation(uint frame) {
    return float(frame % 3u) * (kSsaoTwoPi / 3.0);
}

// Per-pixel rotation of the spiral (McGuire et al. 2012, section 3: a hash of the integer pixel
// coordinates, scaled to spread neighbouring pixels over many turns).
SHARED_FN float ssaoPixelRotation(int x, int y) {
    return float(((3 * x) ^ y) + x * y) * 10.0;
}

// Interleaved gradient noise (Jimenez, "Next Generation Post Processing in Call of Duty:
// Advanced Warfare", SIGGRAPH 2014): a per-pixel offset in [0, 1) for the march steps.
SHARED_FN float ssaoInterleavedNoise(float x, float y) {
    float f = 0.06711056 * x + 0.00583715 * y;
    return fract(52.9829189 * fract(f));
}

// Tap i of n on the spiral, as a direction in the tangent frame (z along the normal): the disc
// radius sqrt((i + 0.5) / n) spaces the taps uniformly in area, so that the lifted directions are
// cosine-distributed (Malley's method); the angle turns `turns` times over the n taps.
SHARED_FN vec3 ssaoTapDirection(int i, int n, float turns, float rotation) {
    float alpha = (float(i) + 0.5) / float(n);
    float angle = alpha * turns * kSsaoTwoPi + rotation;
    float rho = sqrt(alpha);
    return vec3(rho * cos(angle), rho * sin(angle), sqrt(maxF(1.0 - alpha, 0.0)));
}

// An orthonormal tangent frame around unit n (Duff et al., "Building an Orthonormal Basis,
// Revisited", JCGT 2017). Returns the first tangent; the second is cross(n, t).
SHARED_FN vec3 ssaoTangent(vec3 n) {
    float s = n.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (s + n.z);
    float b = n.x * n.y * a;
    return vec3(1.0 + s * n.x * n.x * a, s * b, -s * n.x);
}

// Does the visible surface at a march point occlude it? x: the march point; camera; q, nq, dq:
// the G-buffer position, normal and camera distance of the pixel x projects to (dq <= 0: sky).
// Occluded when x lies behind that surface as seen from the camera, by less than `thickness`
// (a surface far in front is a foreground object, not an occluder of p), and below its tangent
// plane by more than `planeEps` (so a plane never occludes points above itself, whatever the
// pixel quantization of the lookup).
SHARED_FN bool ssaoOccludes(vec3 x, vec3 camera, vec3 q, vec3 nq, float dq, float thickness,
                            float planeEps) {
    if (dq <= 0.0) return false;
    float dx = length(x - camera);
    if (dx <= dq || dx - dq > thickness) return false;
    return dot(x - q, nq) < -planeEps;
}

// Temporal accumulation: the weight of this frame's estimate after `count` accumulated frames
// (a running mean over at most `maxCount` frames, then an exponential average).
SHARED_FN float ssaoHistoryWeight(float count, float maxCount) {
    return 1.0 / minF(count + 1.0, maxCount);
}

// Reprojected history is trusted when the distance it stored for its surface matches the
// distance of this pixel's surface from the previous camera within 2 % (+ 5 cm).
SHARED_FN bool ssaoHistoryMatches(float storedDistance, float expectedDistance) {
    return abs(storedDistance - expectedDistance) <= 0.02 * expectedDistance + 0.05;
}

// The analytic AO of the floor of a 90 degree corner (an infinite wall meeting an infinite
// floor) at distance d from the wall, c = d / r: the directions that hit the wall within r are
// those with w.x < -c (wall at x = -d, hit at t = d / -w.x). By Nusselt's analogue the
// cosine-weighted measure of a set of directions over pi is the area of its projection onto the
// unit disc over pi; {w.x < -c} projects onto the circular segment of area acos(c) - c sqrt(1-c^2).
SHARED_FN float ssaoCornerAo(float c) {
    if (c >= 1.0) return 1.0;
    float cc = maxF(c, 0.0);
    return 1.0 - (acos(cc) - cc * sqrt(1.0 - cc * cc)) / kSharedPi;
}

MERIDIAN_SHARED_END

#endif
