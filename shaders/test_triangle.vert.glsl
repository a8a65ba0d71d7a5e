// gfx test: one triangle whose corners (NDC) come from push constants.
#version 460
layout(push_constant) uniform Params {
    vec4 corners[3]; // xy used
};
void main() {
    gl_Position = vec4(corners[gl_VertexIndex].xy, 0.0, 1.0);
}
