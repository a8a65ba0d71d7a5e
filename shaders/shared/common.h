// Included first by every header in shaders/shared/: lets one file compile as GLSL (glslc) and as
// C++ (with glm), so the CPU reference a test uses is the very formula the shader runs.
//
// Rules for shared headers:
//   - include guards (#ifndef), never #pragma once (GLSL has none);
//   - wrap C++-visible code in MERIDIAN_SHARED_BEGIN / MERIDIAN_SHARED_END;
//   - functions are declared `SHARED_FN float f(vec3 n)`; no references, no out parameters,
//     no overloading on GLSL built-in names;
//   - constants are `SHARED_CONST float kName = 1.0;` (no `f` suffix: GLSL 4.5 accepts none).
#ifndef MERIDIAN_SHARED_COMMON_H
#define MERIDIAN_SHARED_COMMON_H

#if defined(__cplusplus) && defined(MERIDIAN_SHARED_NO_GLM)
// Without glm (include/meridian/mbake.h for engines): the small vector types of minivec.h.
#include "minivec.h"
#define MERIDIAN_SHARED_BEGIN                                                                      \
    namespace meridian::shared {                                                                   \
    using namespace meridian::minivec;                                                             \
    using uint = std::uint32_t;
#define MERIDIAN_SHARED_END }
#define SHARED_FN inline
#define SHARED_CONST inline const
#elif defined(__cplusplus)
#define GLM_FORCE_XYZW_ONLY
#include <glm/glm.hpp>
#include <cmath>
#include <cstdint>
#define MERIDIAN_SHARED_BEGIN                                                                      \
    namespace meridian::shared {                                                                   \
    using namespace glm;                                                                           \
    using uint = std::uint32_t;
#define MERIDIAN_SHARED_END }
#define SHARED_FN inline
#define SHARED_CONST inline const
#else
#define MERIDIAN_SHARED_BEGIN
#define MERIDIAN_SHARED_END
#define SHARED_FN
#define SHARED_CONST const
#endif

MERIDIAN_SHARED_BEGIN

SHARED_CONST float kSharedPi = 3.14159265358979323846;

MERIDIAN_SHARED_END

#endif
