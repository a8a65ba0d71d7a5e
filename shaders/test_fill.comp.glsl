// gfx test: writes a hash and an exactly representable float per index, so the CPU can check
// every one of 1M values bit for bit (tests/gfx/test_compute.cpp).
#version 460
layout(local_size_x = 64) in;

layout(set = 0, binding = 0) writeonly buffer Out {
    uvec2 values[];
};
layout(push_constant) uniform Params {
    uint count;
    uint seed;
};

// PCG hash (Jarzynski and Olano, "Hash Functions for GPU Rendering", JCGT 2020).
uint pcgHash(uint v) {
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    uint h = pcgHash(i ^ seed);
    // Every term is an integer below 2^24 or a multiple of 0.25 of one: exact in float.
    float f = float(h & 0xffffu) * 0.25 - float(i % 1000u);
    values[i] = uvec2(h, floatBitsToUint(f));
}
