// gfx test: a constant colour, so coverage is all that the image shows.
#version 460
layout(location = 0) out vec4 color;
void main() {
    color = vec4(1.0, 0.5, 0.25, 1.0);
}
