// Tone map (shaders/shared/tonemap.h): exposure, then the fitted ACES curve. The target is an
// sRGB-format image, so the hardware applies the sRGB transfer function on store.
#version 460
#include "shared/frame.h"
#include "shared/tonemap.h"

layout(location = 0) in vec2 inUv;
layout(location = 0) out vec4 outColor;
layout(set = 0, binding = 0) uniform sampler2D combined;
layout(push_constant) uniform Push {
    ToneMapPush push;
};

void main() {
    vec3 c = texelFetch(combined, ivec2(gl_FragCoord.xy), 0).rgb;
    outColor = vec4(toneMap(c, push.params.x), 1.0);
}
