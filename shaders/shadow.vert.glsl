// Shadow-map pass: depth only, one cascade per draw (push constant: that cascade's matrix). The UV
// goes to shadow.frag.glsl, which cuts out alpha-masked materials (bound only when the scene has
// some: render/shadow_pass.cpp).
#version 460
layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec2 inUv;
layout(location = 0) out vec2 outUv;
layout(push_constant) uniform Push {
    mat4 viewProj;
}
push;
void main() {
    outUv = inUv;
    gl_Position = push.viewProj * vec4(inPosition, 1.0);
}
