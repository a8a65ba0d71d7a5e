// G-buffer pass, vertex stage: world-space attributes (the scene is uploaded flattened, in world
// space: src/render/scene_gpu.cpp).
#version 460
#include "shared/frame.h"

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec4 inTangent;
layout(location = 3) in vec2 inUv;

layout(location = 0) out vec3 outPosition;
layout(location = 1) out vec3 outNormal;
layout(location = 2) out vec4 outTangent;
layout(location = 3) out vec2 outUv;

layout(push_constant) uniform Push {
    GBufferPush push;
};

void main() {
    outPosition = inPosition;
    outNormal = inNormal;
    outTangent = inTangent;
    outUv = inUv;
    gl_Position = push.viewProj * vec4(inPosition, 1.0);
}
