// gfx test: the record test_basis.comp.glsl reads and writes, and the function both the shader
// and the C++ test run on it (std430: every member a vec4, so C++ and GLSL layouts agree).
#ifndef MERIDIAN_SHARED_TEST_BASIS_IO_H
#define MERIDIAN_SHARED_TEST_BASIS_IO_H

#include "basis.h"
#include "common.h"

MERIDIAN_SHARED_BEGIN

struct BasisTestInput {
    vec4 normal; // xyz unit normal
    vec4 e0;     // rgb: irradiance in basis direction 0
    vec4 e1;
    vec4 e2;
    vec4 e3;
};

struct BasisTestOutput {
    vec4 weights;       // basisWeights(normal)
    vec4 irradiance;    // rgb: reconstructIrradiance(normal, e0..e3)
    vec4 weightsSh1;    // basisWeightsSh1(normal)
    vec4 irradianceSh1; // rgb: reconstructIrradianceFor(kBasisSh1, normal, e0..e3)
};

SHARED_FN BasisTestOutput runBasisTest(BasisTestInput v) {
    vec3 n = vec3(v.normal.x, v.normal.y, v.normal.z);
    BasisTestOutput o;
    o.weights = basisWeights(n);
    vec3 e = reconstructIrradiance(n, vec3(v.e0.x, v.e0.y, v.e0.z), vec3(v.e1.x, v.e1.y, v.e1.z),
                                   vec3(v.e2.x, v.e2.y, v.e2.z), vec3(v.e3.x, v.e3.y, v.e3.z));
    o.irradiance = vec4(e.x, e.y, e.z, 0.0);
    o.weightsSh1 = basisWeightsSh1(n);
    vec3 s = reconstructIrradianceFor(kBasisSh1, n, vec3(v.e0.x, v.e0.y, v.e0.z),
                                      vec3(v.e1.x, v.e1.y, v.e1.z), vec3(v.e2.x, v.e2.y, v.e2.z),
                                      vec3(v.e3.x, v.e3.y, v.e3.z));
    o.irradianceSh1 = vec4(s.x, s.y, s.z, 0.0);
    return o;
}

MERIDIAN_SHARED_END

#endif
