// One triangle that covers the screen (no vertex buffer): vertices (-1,-1), (3,-1), (-1,3).
// uv (0,0) is the top-left corner of the framebuffer (Vulkan's clip y points down).
#version 460
layout(location = 0) out vec2 outUv;
void main() {
    outUv = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2);
    gl_Position = vec4(outUv * 2.0 - 1.0, 0.0, 1.0);
}
