// Compose: combined = direct + sky + indirect where there is geometry; elsewhere the sky itself,
// as radiance E_sky(d) / pi for the view direction d (a uniform sky of radiance L_s gives a
// surface facing it the irradiance pi L_s, so the ambient cube divided by pi is the sky's
// radiance seen along d).
#version 460
#include "shared/frame.h"
#include "shared/sky.h"

layout(location = 0) in vec2 inUv;
layout(location = 0) out vec4 outCombined;

layout(set = 0, binding = 0) uniform sampler2D direct;
layout(set = 0, binding = 1) uniform sampler2D sky;
layout(set = 0, binding = 2) uniform sampler2D indirect;
layout(set = 0, binding = 3) uniform sampler2D gPosition;
layout(std140, set = 0, binding = 4) uniform LightingBlock {
    LightingConstants L;
};

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    if (texelFetch(gPosition, px, 0).w > 0.0) {
        vec3 c = texelFetch(direct, px, 0).rgb + texelFetch(sky, px, 0).rgb +
                 texelFetch(indirect, px, 0).rgb;
        outCombined = vec4(c, 1.0);
        return;
    }
    vec2 ndc = inUv * 2.0 - 1.0;
    vec4 far = L.invViewProj * vec4(ndc, 1.0, 1.0);
    vec3 d = normalize(far.xyz / far.w - L.camera.xyz);
    vec3 e = skyAmbientCube(d, L.sky[0].rgb, L.sky[1].rgb, L.sky[2].rgb, L.sky[3].rgb, L.sky[4].rgb,
                            L.sky[5].rgb);
    outCombined = vec4(e / kSharedPi, 1.0);
}
