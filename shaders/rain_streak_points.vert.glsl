// Rain streaks by geometry shader, vertex stage (docs/rain.md): one point per drop; the index
// goes to rain_streak.geom.glsl, which reads the drop, culls it and emits its quad.
#version 460

layout(location = 0) flat out uint outIndex;

void main() {
    outIndex = uint(gl_VertexIndex);
}
