// The few GLSL vector types and functions the shared headers use, for C++ builds without glm:
// include/meridian/mbake.h (the engine reader) compiles encoding.h, basis.h and probe_gi.h with
// them, so an engine gets the very formulas the shaders run without taking a dependency.
// Only what those headers need is here; semantics follow the GLSL 4.50 specification, section 8.
#ifndef MERIDIAN_SHARED_MINIVEC_H
#define MERIDIAN_SHARED_MINIVEC_H

#include <cmath>
#include <cstdint>

namespace meridian::minivec {

template <typename T>
struct tvec2;
template <typename T>
struct tvec3;
template <typename T>
struct tvec4;

// GLSL's constructors: from scalars, a scalar repeated, a wider vector truncated, a vector of
// another component type converted, a narrower vector plus the missing components.
template <typename T>
struct tvec2 {
    T x, y;
    constexpr tvec2() : x(0), y(0) {}
    constexpr explicit tvec2(double s) : x(T(s)), y(T(s)) {}
    constexpr tvec2(double a, double b) : x(T(a)), y(T(b)) {}
    template <typename U>
    constexpr explicit tvec2(tvec2<U> v) : x(T(v.x)), y(T(v.y)) {}
    template <typename U>
    constexpr explicit tvec2(tvec3<U> v) : x(T(v.x)), y(T(v.y)) {}
    template <typename U>
    constexpr explicit tvec2(tvec4<U> v) : x(T(v.x)), y(T(v.y)) {}
    T& operator[](int i) { return i == 0 ? x : y; }
    const T& operator[](int i) const { return i == 0 ? x : y; }
};
template <typename T>
struct tvec3 {
    T x, y, z;
    constexpr tvec3() : x(0), y(0), z(0) {}
    constexpr explicit tvec3(double s) : x(T(s)), y(T(s)), z(T(s)) {}
    constexpr tvec3(double a, double b, double c) : x(T(a)), y(T(b)), z(T(c)) {}
    template <typename U>
    constexpr explicit tvec3(tvec3<U> v) : x(T(v.x)), y(T(v.y)), z(T(v.z)) {}
    template <typename U>
    constexpr explicit tvec3(tvec4<U> v) : x(T(v.x)), y(T(v.y)), z(T(v.z)) {}
    template <typename U>
    constexpr tvec3(tvec2<U> v, double c) : x(T(v.x)), y(T(v.y)), z(T(c)) {}
    T& operator[](int i) { return i == 0 ? x : i == 1 ? y : z; }
    const T& operator[](int i) const { return i == 0 ? x : i == 1 ? y : z; }
};
template <typename T>
struct tvec4 {
    T x, y, z, w;
    constexpr tvec4() : x(0), y(0), z(0), w(0) {}
    constexpr explicit tvec4(double s) : x(T(s)), y(T(s)), z(T(s)), w(T(s)) {}
    constexpr tvec4(double a, double b, double c, double d) : x(T(a)), y(T(b)), z(T(c)), w(T(d)) {}
    template <typename U>
    constexpr explicit tvec4(tvec4<U> v) : x(T(v.x)), y(T(v.y)), z(T(v.z)), w(T(v.w)) {}
    template <typename U>
    constexpr tvec4(tvec3<U> v, double d) : x(T(v.x)), y(T(v.y)), z(T(v.z)), w(T(d)) {}
    T& operator[](int i) { return i == 0 ? x : i == 1 ? y : i == 2 ? z : w; }
    const T& operator[](int i) const { return i == 0 ? x : i == 1 ? y : i == 2 ? z : w; }
};
using vec2 = tvec2<float>;
using vec3 = tvec3<float>;
using vec4 = tvec4<float>;
using ivec2 = tvec2<int>;
using ivec4 = tvec4<int>;

// Component-wise arithmetic, vector-vector and vector-scalar (either side).
#define MERIDIAN_MINIVEC_OPS(V, OP)                                                                \
    template <typename T>                                                                          \
    constexpr V<T> operator OP(V<T> a, V<T> b) {                                                   \
        return apply(a, b, [](T p, T q) { return T(p OP q); });                                    \
    }                                                                                              \
    template <typename T>                                                                          \
    constexpr V<T> operator OP(V<T> a, T s) {                                                      \
        return apply(a, V<T>(s), [](T p, T q) { return T(p OP q); });                              \
    }                                                                                              \
    template <typename T>                                                                          \
    constexpr V<T> operator OP(T s, V<T> a) {                                                      \
        return apply(V<T>(s), a, [](T p, T q) { return T(p OP q); });                              \
    }

template <typename T, typename F>
constexpr tvec2<T> apply(tvec2<T> a, tvec2<T> b, F f) {
    return tvec2<T>(f(a.x, b.x), f(a.y, b.y));
}
template <typename T, typename F>
constexpr tvec3<T> apply(tvec3<T> a, tvec3<T> b, F f) {
    return tvec3<T>(f(a.x, b.x), f(a.y, b.y), f(a.z, b.z));
}
template <typename T, typename F>
constexpr tvec4<T> apply(tvec4<T> a, tvec4<T> b, F f) {
    return tvec4<T>(f(a.x, b.x), f(a.y, b.y), f(a.z, b.z), f(a.w, b.w));
}
MERIDIAN_MINIVEC_OPS(tvec2, +)
MERIDIAN_MINIVEC_OPS(tvec2, -)
MERIDIAN_MINIVEC_OPS(tvec2, *)
MERIDIAN_MINIVEC_OPS(tvec2, /)
MERIDIAN_MINIVEC_OPS(tvec3, +)
MERIDIAN_MINIVEC_OPS(tvec3, -)
MERIDIAN_MINIVEC_OPS(tvec3, *)
MERIDIAN_MINIVEC_OPS(tvec3, /)
MERIDIAN_MINIVEC_OPS(tvec4, +)
MERIDIAN_MINIVEC_OPS(tvec4, -)
MERIDIAN_MINIVEC_OPS(tvec4, *)
MERIDIAN_MINIVEC_OPS(tvec4, /)
#undef MERIDIAN_MINIVEC_OPS

// Compound assignment, as in GLSL.
template <typename V>
constexpr V& operator+=(V& a, V b) {
    return a = a + b;
}
template <typename V>
constexpr V& operator-=(V& a, V b) {
    return a = a - b;
}
template <typename V>
constexpr V& operator*=(V& a, V b) {
    return a = a * b;
}
template <typename V>
constexpr V& operator*=(V& a, float s) {
    return a = a * s;
}

inline float dot(vec2 a, vec2 b) {
    return a.x * b.x + a.y * b.y;
}
inline float dot(vec3 a, vec3 b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline float dot(vec4 a, vec4 b) {
    return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
}
inline float length(vec2 a) {
    return std::sqrt(dot(a, a));
}
inline float length(vec3 a) {
    return std::sqrt(dot(a, a));
}
inline vec3 normalize(vec3 a) {
    return a / length(a);
}
using std::abs;
using std::floor;
using std::sqrt;
inline vec2 floor(vec2 a) {
    return vec2(std::floor(a.x), std::floor(a.y));
}
inline vec3 floor(vec3 a) {
    return vec3(std::floor(a.x), std::floor(a.y), std::floor(a.z));
}
inline float max(float a, float b) {
    return a > b ? a : b;
}
inline float min(float a, float b) {
    return a < b ? a : b;
}
inline vec4 max(vec4 a, vec4 b) {
    return apply(a, b, [](float p, float q) { return p > q ? p : q; });
}
inline vec3 max(vec3 a, vec3 b) {
    return vec3(a.x > b.x ? a.x : b.x, a.y > b.y ? a.y : b.y, a.z > b.z ? a.z : b.z);
}
inline vec4 min(vec4 a, vec4 b) {
    return apply(a, b, [](float p, float q) { return p < q ? p : q; });
}
// GLSL mix(x, y, a) = x * (1 - a) + y * a.
inline float mix(float x, float y, float a) {
    return x * (1.0f - a) + y * a;
}
inline vec3 mix(vec3 x, vec3 y, float a) {
    return x * (1.0f - a) + y * a;
}
inline vec4 mix(vec4 x, vec4 y, float a) {
    return x * (1.0f - a) + y * a;
}

} // namespace meridian::minivec

#endif
