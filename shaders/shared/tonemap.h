// Tone mapping: scene-referred linear radiance -> display-referred linear [0, 1], before the sRGB
// transfer function. C++ and GLSL both compile this file (shaders/shared/common.h).
//
// The operator is the ACES filmic curve as fitted by Krzysztof Narkowicz, "ACES Filmic Tone Mapping
// Curve" (2016, knarkowicz.wordpress.com): a rational fit of the ACES RRT + ODT applied per
// channel,
//
//     f(x) = x (a x + b) / (x (c x + d) + e),  a = 2.51, b = 0.03, c = 2.43, d = 0.59, e = 0.14,
//
// clamped to [0, 1]. The curve maps 0 to 0, rises with slope 0.03 / 0.14 at black,
// has a toe and a shoulder, gives 0.80 at x = 1 and 0.97 at x = 4, and exceeds 1 past
// x = 7.2 (its limit is 2.51 / 2.43 > 1), hence the clamp.
//
// Exposure is a linear multiplier in front of the curve: x = radiance * exposure. With
// exposureFromEv100 it follows the photographic convention (Lagarde & de Rousiers, "Moving
// Frostbite to Physically Based Rendering", SIGGRAPH 2014 course notes, section 5.1): a scene of
// luminance L metered at EV100 is exposed by 1 / (1.2 * 2^EV100), so that mid-grey lands at the
// sensor's saturation-based middle.
#ifndef MERIDIAN_SHARED_TONEMAP_H
#define MERIDIAN_SHARED_TONEMAP_H

#include "common.h"
#include "render_math.h"

MERIDIAN_SHARED_BEGIN

// Narkowicz's fitted ACES curve for one channel (input already exposed).
SHARED_FN float acesFittedChannel(float x) {
    float v = maxF(x, 0.0);
    float y = (v * (2.51 * v + 0.03)) / (v * (2.43 * v + 0.59) + 0.14);
    return saturateF(y);
}

SHARED_FN vec3 acesFitted(vec3 c) {
    return vec3(acesFittedChannel(c.x), acesFittedChannel(c.y), acesFittedChannel(c.z));
}

// Lagarde & de Rousiers 2014, eq. for saturation-based exposure: 1 / (1.2 * 2^EV100).
SHARED_FN float exposureFromEv100(float ev100) {
    return 1.0 / (1.2 * exp2(ev100));
}

// The whole operator: exposed linear radiance -> display linear in [0, 1].
SHARED_FN vec3 toneMap(vec3 radiance, float exposure) {
    return acesFitted(radiance * exposure);
}

MERIDIAN_SHARED_END

#endif
