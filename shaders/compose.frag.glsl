// Compose: lit = direct + SSAO x (sky + indirect) where there is geometry (SSAO darkens the
// ambient terms only, docs/ssao.md); then the screen-space reflections are blended in,
// combined = (1 - a) lit + a ssr.rgb with a = the reflectance SSR computed (docs/ssr.md).
// Elsewhere the sky itself, as radiance E_sky(d) / pi for the view direction d (a uniform sky of
// radiance L_s gives a surface facing it the irradiance pi L_s, so the ambient cube divided by pi
// is the sky's radiance seen along d). Last, the volumetric fog: one fetch of the integrated
// froxel volume and fogApply (shared/fog.h, docs/fog.md) at the pixel's view depth (the whole
// range for the sky). Outputs: 0 combined, 1 lit ("combined_ssao" layer), 2 the fetched fog
// texel (rgb in-scattering, a transmittance: the fog_inscatter / fog_transmittance layers).
// Over it all the rain layer (render/rain_pass.h: premultiplied streaks, fogged one by one,
// docs/rain.md): combined = combined (1 - rain.a) + rain.rgb.
// With the physically based sky (L.terms.w = 1, docs/sky.md) the background is the sky-view
// LUTs of the sun and the night light times their irradiances, the sun's limb-darkened disc
// and the moon's sunlit face through the transmittance LUT, under the overcast layer (cover c: (1 -
// c) clear + c overcast), plus the night-sky floor. A surface beyond the fog's range is seen
// through the aerial-perspective volume's air first (aerialPerspective), then the fog's.
#version 460
#include "shared/atmosphere.h"
#include "shared/fog.h"
#include "shared/frame.h"
#include "shared/sky.h"

layout(location = 0) in vec2 inUv;
layout(location = 0) out vec4 outCombined;
layout(location = 1) out vec4 outLit;
layout(location = 2) out vec4 outFog;

layout(set = 0, binding = 0) uniform sampler2D direct;
layout(set = 0, binding = 1) uniform sampler2D sky;
layout(set = 0, binding = 2) uniform sampler2D indirect;
layout(set = 0, binding = 3) uniform sampler2D gPosition;
layout(std140, set = 0, binding = 4) readonly buffer LightingBlock {
    LightingConstants L;
};
layout(set = 0, binding = 5) uniform sampler2D ssao;      // r = AO (render/ssao_pass.h)
layout(set = 0, binding = 6) uniform sampler2D ssr;       // rgb reflected radiance, a reflectance
layout(set = 0, binding = 7) uniform sampler3D fogVolume; // render/fog_pass.h FogPass::integrated
layout(std140, set = 0, binding = 8) readonly buffer FogBlock {
    FogConstants F;
};
layout(set = 0, binding = 9) uniform sampler2D rainLayer;   // premultiplied rgb, a coverage
layout(set = 0, binding = 10) uniform sampler2D skyViewSun; // render/sky_pass.h
layout(set = 0, binding = 11) uniform sampler2D skyViewNight;
layout(set = 0, binding = 12) uniform sampler2D transmittanceLut;
layout(std140, set = 0, binding = 13) readonly buffer SunBlock {
    AtmosphereConstants S;
};
layout(std140, set = 0, binding = 14) readonly buffer NightBlock {
    AtmosphereConstants N;
};
layout(set = 0, binding = 15) uniform sampler3D aerialVolume; // render/sky_pass.h

// A surface's radiance through the air beyond the fog's range, from the aerial-perspective
// volume at the surface's view depth (docs/sky.md "Aerial perspective"); the fog's volume then
// carries it to the camera. Within the range the air is the fog's.
vec3 aerialPerspective(vec3 c, float viewDepth) {
    if (L.terms.w < 0.5 || S.aerial.z < 0.5 || viewDepth <= S.view.w) return c;
    vec2 w = atmosphereAerialCoord(viewDepth, S.view.w, S.aerial.x * 1000.0, S.aerial.y);
    return atmosphereAerialApply(c, textureLod(aerialVolume, vec3(inUv, w.x), 0.0), w.y);
}

// The physically based sky's radiance along the unit world direction d.
vec3 physicalSky(vec3 d) {
    float r = S.radii.x + S.camera.w;
    vec3 s = S.sunDirection.xyz;
    vec3 clear =
        atmosphereSampleSkyView(skyViewSun, S, r, d, s) * S.sunIrradiance.rgb +
        atmosphereSampleSkyView(skyViewNight, N, r, d, N.sunDirection.xyz) * N.sunIrradiance.rgb;
    // The sun's disc, limb-darkened, seen through the atmosphere (nothing below the horizon).
    float angle = acos(clamp(dot(d, s), -1.0, 1.0));
    if (angle < S.radii.w) {
        vec3 T = atmosphereSampleTransmittance(transmittanceLut, S, r, d.z);
        clear += S.sunIrradiance.rgb * T * atmosphereLimbDarkening(angle, S.radii.w) *
                 atmosphereSunDiscRadiance(S.radii.w);
    }
    // The moon's disc: its sunlit face (the phase from the sun's and the moon's true positions),
    // uniformly bright, seen through the same atmosphere (docs/sky.md "The moon").
    if (S.moon.w > 0.0 && atmosphereMoonLit(d, S.moon.xyz, s, S.moon.w) > 0.0)
        clear += S.moonRadiance.rgb * atmosphereSampleTransmittance(transmittanceLut, S, r, d.z);
    float cover = S.cloud.x;
    return (1.0 - cover) * clear + cover * S.overcast.rgb + S.skyFloor.rgb;
}

vec4 overRain(vec3 c, ivec2 px) {
    vec4 r = texelFetch(rainLayer, px, 0);
    return vec4(c * (1.0 - r.a) + r.rgb, 1.0);
}

// The fog between the camera and view depth `viewDepth` at this pixel: the one fetch.
vec4 fogTexel(float viewDepth) {
    return textureLod(
        fogVolume, fogVolumeCoord(inUv, viewDepth, F.camera.w, F.forward.w, float(F.grid.z)), 0.0);
}

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    vec4 position = texelFetch(gPosition, px, 0);
    if (position.w > 0.0) {
        float ao = texelFetch(ssao, px, 0).r;
        vec3 c = texelFetch(direct, px, 0).rgb +
                 ao * (texelFetch(sky, px, 0).rgb + texelFetch(indirect, px, 0).rgb);
        outLit = vec4(c, 1.0);
        vec4 reflection = texelFetch(ssr, px, 0);
        c = mix(c, reflection.rgb, reflection.a);
        float viewDepth = fogViewDepth(position.xyz, F.camera.xyz, F.forward.xyz);
        outFog = fogTexel(viewDepth);
        outCombined = overRain(fogApply(aerialPerspective(c, viewDepth), outFog), px);
        return;
    }
    vec2 ndc = inUv * 2.0 - 1.0;
    vec4 far = L.invViewProj * vec4(ndc, 1.0, 1.0);
    vec3 d = normalize(far.xyz / far.w - L.camera.xyz);
    if (L.terms.w > 0.5) {
        outLit = vec4(physicalSky(d), 1.0);
    } else {
        vec3 e = skyAmbientCube(d, L.sky[0].rgb, L.sky[1].rgb, L.sky[2].rgb, L.sky[3].rgb,
                                L.sky[4].rgb, L.sky[5].rgb);
        outLit = vec4(e / kSharedPi, 1.0);
    }
    outFog = fogTexel(F.camera.w);
    vec3 background = outLit.rgb;
    if (L.terms.w > 0.5 && F.airRayleigh.w > 0.0) {
        // The volume holds the air of the range too: the sky from the range's end on, so that
        // the first metres are not counted twice (docs/fog.md "Air").
        MediumSample m =
            fogAirMedium(F.airRayleigh, F.airMie, F.airExtinction, F.airAbsorption, F.camera.xyz);
        vec3 source = fogAirSource(m, dot(F.lightDirection.xyz, d), F.airExtinction.w,
                                   F.lightIrradiance.rgb, F.ambient.rgb);
        float dist = F.camera.w / max(dot(d, F.forward.xyz), 1e-3);
        background = fogSkyBeyondRange(background, source, m.extinction, dist);
    }
    outCombined = overRain(fogApply(background, outFog), px);
}
