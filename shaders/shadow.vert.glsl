// Shadow-map pass: depth only, one cascade per draw (push constant: that cascade's matrix).
#version 460
layout(location = 0) in vec3 inPosition;
layout(push_constant) uniform Push {
    mat4 viewProj;
}
push;
void main() {
    gl_Position = push.viewProj * vec4(inPosition, 1.0);
}
