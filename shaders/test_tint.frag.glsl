// gfx test: samples a texture (push-descriptor combined sampler) and multiplies a tint.
#version 460
layout(location = 0) in vec2 uv;
layout(location = 0) out vec4 color;
layout(set = 0, binding = 0) uniform sampler2D source;
layout(push_constant) uniform Params {
    vec4 tint;
};
void main() {
    color = texture(source, uv) * tint;
}
