// Shadow-map pass, fragment stage for scenes with alpha-masked materials: a fragment where the
// material's alpha is below its cutoff casts no shadow (shaders/include/scene_material.glsl: the
// same materials, bindings and cut-out test as the G-buffer, shared/alpha.h as the baker's rays).
// Depth is written by the fixed function.
#version 460
#include "include/scene_material.glsl"

layout(location = 0) in vec2 inUv;

void main() {
    Material m = fragmentMaterial();
    if (m.params.w <= 0.0) return; // opaque: no texture read
    if (alphaCutsOut(m, baseColorTexel(m, inUv).a)) discard;
}
