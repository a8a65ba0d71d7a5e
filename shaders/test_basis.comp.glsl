// gfx test: shaders/shared/basis.h compiled as GLSL, against the C++ compile of the same file
// (tests/gfx/test_shared_header.cpp).
#version 460
#include "shared/basis.h"
#include "shared/test_basis_io.h"

layout(local_size_x = 64) in;
layout(set = 0, binding = 0) readonly buffer Inputs {
    BasisTestInput inputs[];
};
layout(set = 0, binding = 1) writeonly buffer Outputs {
    BasisTestOutput outputs[];
};
layout(push_constant) uniform Params {
    uint count;
};

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    BasisTestInput v = inputs[i];
    outputs[i] = runBasisTest(v);
}
