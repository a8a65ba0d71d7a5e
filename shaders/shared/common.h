// Included first by every header in shaders/shared/: lets one file compile as GLSL (glslc) and as
// C++ (with glm), so the CPU reference a test uses is the very formula the shader runs.
//
// Rules for shared headers:
//   - include guards (#ifndef), never #pragma once (GLSL has none);
//   - wrap C++-visible code in MERIDIAN_SHARED_BEGIN / MERIDIAN_SHARED_END;
//   - functions are declared `SHARED_FN float f(vec3 n)`; no references, no out parameters,
//     no overloading on GLSL built-in names;
//   - constants are `SHARED_CONST float kName = 1.0;` (no `f` suffix: GLSL 4.5 accepts none);
//   - a function that reads a texture takes a `SharedTexture2D` and reads it with sharedFetch()
//     (below), so that the whole kernel, fetches included, is one function for both languages;
//   - a struct that is a uniform block or push-constant block gets SHARED_SIZE_CHECK(Type, bytes)
//     after it: C++ checks the size at compile time, gfx checks it against SPIR-V reflection.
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
#define SHARED_SIZE_CHECK(Type, bytes)                                                             \
    static_assert(sizeof(Type) == (bytes), #Type " must match its std140/GLSL layout")
#elif defined(__cplusplus)
#define GLM_FORCE_XYZW_ONLY
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#define MERIDIAN_SHARED_BEGIN                                                                      \
    namespace meridian::shared {                                                                   \
    using namespace glm;                                                                           \
    using uint = std::uint32_t;
#define MERIDIAN_SHARED_END }
#define SHARED_FN inline
#define SHARED_CONST inline const
#define SHARED_SIZE_CHECK(Type, bytes)                                                             \
    static_assert(sizeof(Type) == (bytes), #Type " must match its std140/GLSL layout")
#else
#define MERIDIAN_SHARED_BEGIN
#define MERIDIAN_SHARED_END
#define SHARED_FN
#define SHARED_CONST const
#define SHARED_SIZE_CHECK(Type, bytes)
#endif

MERIDIAN_SHARED_BEGIN

SHARED_CONST float kSharedPi = 3.14159265358979323846;

MERIDIAN_SHARED_END

// ---- Texture fetches ----
// A shared kernel reads its textures by texel index only (no filtering, no sampler state), so
// that the C++ evaluation reads exactly the values the GPU reads:
//   GLSL: SharedTexture2D is sampler2D and sharedFetch(t, texel) is texelFetch(t, texel, 0);
//   C++:  SharedTexture2D is a reference to an image in memory (not owned) and sharedFetch()
//         converts a texel as Vulkan does (spec, "Texel Input Operations": UNORM8 c -> c / 255,
//         "Conversion to RGBA": absent G and B read 0, absent A reads 1).
// Kernels clamp their texel coordinates themselves; a C++ fetch outside the image returns 0, as
// robustImageAccess would.
#ifdef __cplusplus
namespace meridian::shared {
#ifdef MERIDIAN_SHARED_NO_GLM
using namespace meridian::minivec;
#else
using namespace glm;
#endif

struct SharedTexture2D {
    int width = 0;
    int height = 0;
    int components = 0; // 1..4 stored per texel
    // Either UNORM8 texels, `components` bytes each, rows of `width` texels...
    const std::uint8_t* unorm8 = nullptr;
    // ...or 32-bit float components: component c of texel (x, y) is
    // f32[c][(y * width + x) * stride] (interleaved: f32[c] = data + c and stride = components;
    // planar: one array per component and stride = 1).
    const float* f32[4] = {nullptr, nullptr, nullptr, nullptr};
    int stride = 1;
};

// UNORM8 texels, `components` interleaved bytes each (R8G8B8A8_UNORM: 4).
inline SharedTexture2D sharedTextureUnorm8(const std::uint8_t* data, int width, int height,
                                           int components) {
    SharedTexture2D t;
    t.width = width;
    t.height = height;
    t.components = components;
    t.unorm8 = data;
    return t;
}

// 32-bit float texels, `components` interleaved floats each (R32G32_SFLOAT: 2).
inline SharedTexture2D sharedTextureFloat(const float* data, int width, int height,
                                          int components) {
    SharedTexture2D t;
    t.width = width;
    t.height = height;
    t.components = components;
    for (int c = 0; c < components && c < 4; ++c) t.f32[c] = data + c;
    t.stride = components;
    return t;
}

// 32-bit float texels whose components live in separate arrays (r, then g; g may be null).
inline SharedTexture2D sharedTexturePlanes(const float* r, const float* g, int width, int height) {
    SharedTexture2D t;
    t.width = width;
    t.height = height;
    t.components = g ? 2 : 1;
    t.f32[0] = r;
    t.f32[1] = g;
    return t;
}

inline vec4 sharedFetch(SharedTexture2D t, ivec2 texel) {
    vec4 out(0.0f, 0.0f, 0.0f, 1.0f);
    if (texel.x < 0 || texel.y < 0 || texel.x >= t.width || texel.y >= t.height)
        return vec4(0.0f);
    const std::size_t i = std::size_t(texel.y) * std::size_t(t.width) + std::size_t(texel.x);
    for (int c = 0; c < t.components && c < 4; ++c) {
        if (t.unorm8)
            out[c] = float(t.unorm8[i * std::size_t(t.components) + std::size_t(c)]) / 255.0f;
        else
            out[c] = t.f32[c][i * std::size_t(t.stride)];
    }
    return out;
}

} // namespace meridian::shared
#else
#define SharedTexture2D sampler2D
#define sharedFetch(t, texel) texelFetch(t, texel, 0)
#endif

#endif
