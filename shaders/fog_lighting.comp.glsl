// Fog pass 2, lighting: the light each froxel scatters towards the camera, per metre,
// S = sigma_s * L_in with L_in the phase-weighted incident radiance: the main light through its
// cascaded shadow map (god rays and volumetric shadows), the sky's ambient cube (isotropic), and
// the scene's point and spot lights (culled per workgroup, below), with the Henyey-Greenstein
// phase function (shaders/shared/fog.h), plus the atmosphere's air (fogAirSource). With
// temporal reprojection on, the result is blended
// with the previous frame's volume at the same world point (the slices' jitter then averages over
// the slice). Output: rgb S, a the density (the accumulation pass derives sigma_t from it).
#version 460
#include "shared/fog.h"
#include "shared/shadow.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;

layout(set = 0, binding = 0, r16f) uniform readonly image3D densityIn;
layout(set = 0, binding = 1, rgba16f) uniform writeonly image3D lightOut;
layout(set = 0, binding = 2) uniform sampler3D history;
layout(set = 0, binding = 3) uniform sampler2DArrayShadow shadowMaps;
// Read-only storage, not uniform: lavapipe would recompile the shader for every new value
// of a uniform that steers a branch or a loop, and keep each copy (docs/gfx.md).
layout(std140, set = 0, binding = 4) readonly buffer FogBlock {
    FogConstants F;
};
layout(std430, set = 0, binding = 5) readonly buffer LightBlock {
    FogLight lights[];
};
// The sky pass's multiple-scattering LUT (render/sky_pass.h; a 1 x 1 stand-in when unbound).
layout(set = 0, binding = 6) uniform sampler2D multiScatterLut;

// The light reaching p already scattered in the air, as isotropic radiance (docs/fog.md "Air"):
// Psi_ms at p's altitude for each light's cos(zenith) times its irradiance at the top (Hillaire
// 2020, equation 11), under the overcast layer as the sky is (docs/sky.md "Clouds"). The planet's
// curvature is nil over the froxel range, so cos(zenith) is the light's world z.
vec3 airMultiScatter(vec3 p) {
    if (F.airSun.w < 0.5) return F.ambient.rgb;
    AtmosphereConstants a;
    a.radii = vec4(F.airSunMs.w, F.airNight.w, 0.0, 0.0);
    float h = max(p.z, 0.0) * 0.001;
    return atmosphereSampleMultiScatter(multiScatterLut, a, h, F.airSun.z) * F.airSunMs.rgb +
           atmosphereSampleMultiScatter(multiScatterLut, a, h, F.airNight.z) * F.airNightMs.rgb +
           F.airSkyMs.rgb;
}

// One hardware 2 x 2 comparison tap of the first cascade that holds p: the froxels are far
// larger than a shadow texel, and the jitter and temporal blend filter the rest.
float sunVisibility(vec3 p) {
    if (F.lightDirection.w < 0.5) return 1.0;
    for (int c = 0; c < kCascadeCount; ++c) {
        vec4 s = F.cascade[c] * vec4(p, 1.0);
        vec3 coord = s.xyz / s.w;
        if (!insideCascade(coord, 1.0, F.shadow.x)) continue;
        // Compute shaders have no implicit derivatives: zero gradients read mip 0.
        return textureGrad(shadowMaps, vec4(coord.xy, float(c), coord.z - F.shadow.y), vec2(0.0),
                           vec2(0.0));
    }
    return 1.0; // beyond the last cascade: unshadowed
}

// Light culling per workgroup (a 4 x 4 x 4 block of froxels): the block's bounding sphere, from
// the 8 corners of its frustum piece, against each light's range sphere. A light whose range
// misses the sphere gives every froxel of the block exactly 0 (its range window ends at the
// range), so the culling changes no value, only the cost. The survivors are a bit mask
// (render/fog_pass.cpp caps the lights at 1024), walked in index order so that the sum's order,
// and the result, do not depend on thread timing.
const uint kMaxFogLightWords = 32u;
shared uint tileMask[kMaxFogLightWords];
shared vec3 tileCorners[8];

void cullLights() {
    if (F.counts.x == 0) return; // uniform: no lights, no culling (and no barriers)
    // Threads 0..7 find one corner each (x from bit 0, y from bit 1, far slice from bit 2);
    // every thread clears part of the mask.
    uint words = (uint(F.counts.x) + 31u) / 32u;
    for (uint w = gl_LocalInvocationIndex; w < words; w += 64u) tileMask[w] = 0u;
    ivec3 lo = ivec3(gl_WorkGroupID) * ivec3(gl_WorkGroupSize);
    ivec3 hi = min(lo + ivec3(gl_WorkGroupSize), F.grid.xyz);
    uint c = gl_LocalInvocationIndex;
    if (c < 8u) {
        vec2 uv = vec2(float((c & 1u) != 0u ? hi.x : lo.x) / float(F.grid.x),
                       float((c & 2u) != 0u ? hi.y : lo.y) / float(F.grid.y));
        float z = fogSliceDepth(float((c & 4u) != 0u ? hi.z : lo.z) / float(F.grid.z), F.camera.w,
                                F.forward.w);
        tileCorners[c] = fogPointAtDepth(F.camera.xyz, F.forward.xyz,
                                         fogRayDirection(F.invViewProj, F.camera.xyz, uv), z);
    }
    barrier();
    vec3 centre = vec3(0.0);
    for (int i = 0; i < 8; ++i) centre += tileCorners[i];
    centre *= 0.125;
    float radius = 0.0;
    for (int i = 0; i < 8; ++i) radius = max(radius, distance(tileCorners[i], centre));
    for (uint i = gl_LocalInvocationIndex; i < uint(F.counts.x); i += 64u) {
        vec4 pr = lights[i].positionRange;
        if (pr.w <= 0.0 || distance(pr.xyz, centre) <= radius + pr.w + 0.01)
            atomicOr(tileMask[i >> 5u], 1u << (i & 31u));
    }
    barrier();
}

void main() {
    // Every thread of the workgroup takes part in the culling (barriers), then the ones outside
    // the grid leave.
    cullLights();
    ivec3 id = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(id, F.grid.xyz))) return;
    vec3 v = fogRayDirection(F.invViewProj, F.camera.xyz, fogFroxelUv(id, F.grid.xyz));
    float t = (float(id.z) + F.noise.z) / float(F.grid.z);
    vec3 p =
        fogPointAtDepth(F.camera.xyz, F.forward.xyz, v, fogSliceDepth(t, F.camera.w, F.forward.w));
    float rho = imageLoad(densityIn, id).r;
    float g = F.absorption.w;

    vec3 radiance = F.ambient.rgb;
    vec3 l = F.lightDirection.xyz;
    vec3 sun = F.lightIrradiance.rgb * sunVisibility(p);
    radiance += fogPhaseHG(dot(l, v), g) * sun;
    uint words = (uint(F.counts.x) + 31u) / 32u;
    for (uint w = 0u; w < words; ++w) {
        uint bits = tileMask[w];
        while (bits != 0u) {
            int i = int(w * 32u) + findLSB(bits);
            bits &= bits - 1u;
            FogLight light = lights[i];
            vec3 e = fogPunctualIrradiance(p, light.positionRange, light.intensity,
                                           light.spotDirection, light.spotParams);
            if (e.r + e.g + e.b <= 0.0) continue;
            vec3 d = light.positionRange.xyz - p;
            vec3 toLight = d / max(length(d), 1e-4);
            radiance += fogPhaseHG(dot(toLight, v), g) * e;
        }
    }
    // The atmosphere's air, the same medium (docs/fog.md "Air"): lit by the main light through
    // the same shadow and by its multiple scattering, with its own phase functions; the point
    // lights are left to the fog (the air scatters 10^-5 of them per metre).
    vec3 air = vec3(0.0);
    if (F.airRayleigh.w > 0.0) {
        MediumSample m = fogAirMedium(F.airRayleigh, F.airMie, F.airExtinction, F.airAbsorption, p);
        air = fogAirSource(m, dot(l, v), F.airExtinction.w, sun, airMultiScatter(p));
    }
    vec4 current = vec4(rho * F.scattering.rgb * radiance + air, rho);

    if (F.prevCamera.w > 0.5) {
        vec4 clip = F.prevViewProj * vec4(p, 1.0);
        if (clip.w > 0.0) {
            vec2 uv = clip.xy / clip.w * 0.5 + 0.5;
            float tp = fogSliceCoord(fogViewDepth(p, F.prevCamera.xyz, F.prevForward.xyz),
                                     F.camera.w, F.forward.w);
            vec3 coord = vec3(uv, tp);
            if (all(greaterThanEqual(coord, vec3(0.0))) && all(lessThanEqual(coord, vec3(1.0))))
                current = mix(current, textureLod(history, coord, 0.0), F.prevForward.w);
        }
    }
    imageStore(lightOut, id, current);
}
