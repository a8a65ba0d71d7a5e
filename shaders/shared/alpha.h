// Alpha cut-out (glTF 2.0 alphaMode MASK, specification section 3.9.4 "Alpha Coverage"): the
// surface is there where alpha = baseColorFactor.a * baseColorTexture.a is at least alphaCutoff,
// and absent (fully transparent) elsewhere. A cutoff of 0 or less means an opaque material.
// C++ (scene/world.cpp alphaCovers: the Embree ray filter, the height field) and GLSL (the
// G-buffer and shadow fragment shaders) both compile this file (shaders/shared/common.h).
#ifndef MERIDIAN_SHARED_ALPHA_H
#define MERIDIAN_SHARED_ALPHA_H

#include "common.h"

MERIDIAN_SHARED_BEGIN

SHARED_FN bool alphaKeeps(float factorAlpha, float textureAlpha, float cutoff) {
    return cutoff <= 0.0 || factorAlpha * textureAlpha >= cutoff;
}

MERIDIAN_SHARED_END

#endif
