// G-buffer pass, fragment stage. Targets (src/render/gbuffer.h):
//   0 albedo   RGBA8 sRGB: linear albedo (wet-darkened), a = wetness
//   1 normal   RGBA16F:    world normal (normal-mapped, facing the camera), a = roughness
//   2 position RGBA32F:    world position, a = distance from the camera (0 = no geometry)
#version 460
#include "shared/frame.h"
#include "include/scene_material.glsl"
#include "shared/worldao.h"

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec4 inTangent;
layout(location = 3) in vec2 inUv;

layout(location = 0) out vec4 outAlbedo;
layout(location = 1) out vec4 outNormal;
layout(location = 2) out vec4 outPosition;

// Set 0 bindings 0-2 (materials, triangle materials, base-colour textures) and the alpha cut-out
// come from shaders/include/scene_material.glsl, shared with the shadow pass.
layout(set = 0, binding = 3) uniform sampler2DArray normalTextures;
// The world-AO texture (render/world_ao.h): g = the topmost surface height, for rain exposure.
layout(set = 0, binding = 4) uniform sampler2D worldAoHeight;

layout(push_constant) uniform Push {
    GBufferPush push;
};

// Rain exposure (shared/worldao.h rainExposureEvaluate); without rain the wetness is 0 anyway.
float rainExposure(vec3 p) {
    if (push.camera.w <= 0.0) return 1.0;
    return rainExposureEvaluate(worldAoHeight, push.worldAoSize.xy, push.worldAoField,
                                push.exposure, p);
}

void main() {
    Material m = fragmentMaterial();
    vec4 texel = baseColorTexel(m, inUv);
    if (alphaCutsOut(m, texel.a)) discard;
    vec3 albedo = m.baseColor.rgb * texel.rgb;

    vec3 n = normalize(inNormal);
    if (m.layers.y >= 0) {
        // Tangent-space normal map (glTF 2.0: +Y up in the texture, bitangent = cross(N, T) * w).
        vec3 t = inTangent.xyz - n * dot(n, inTangent.xyz);
        if (dot(t, t) > 1e-12) {
            t = normalize(t);
            vec3 b = cross(n, t) * (inTangent.w < 0.0 ? -1.0 : 1.0);
            vec3 tn = texture(normalTextures, vec3(inUv, float(m.layers.y))).xyz * 2.0 - 1.0;
            tn.xy *= m.params.z;
            n = normalize(t * tn.x + b * tn.y + n * max(tn.z, 1e-3));
        }
    }
    // Two-sided lighting: a surface seen from its back is lit as a surface facing the viewer.
    if (!gl_FrontFacing) n = -n;

    // Wet surfaces (shared/worldao.h surfaceWetness): up-facing surfaces out in the rain darken
    // and get glossier; walls and floors under an overhang stay dry.
    float wetness = surfaceWetness(push.camera.w, n.z, rainExposure(inPosition));
    albedo *= wetAlbedoScale(wetness);
    float roughness = wetRoughness(m.params.x, wetness);

    outAlbedo = vec4(albedo, wetness);
    outNormal = vec4(n, roughness);
    outPosition = vec4(inPosition, max(length(inPosition - push.camera.xyz), 1e-6));
}
