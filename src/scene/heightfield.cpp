#include "scene/heightfield.h"

#include "core/error.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <array>
#include <cmath>

namespace meridian::scene {

HeightField buildHeightField(const RayScene& rays, vec2 origin, vec2 size, float texelSize,
                             const std::function<bool(int x, int y)>& wanted) {
    if (!(texelSize > 0.0f) || !std::isfinite(texelSize))
        fail("height field: texel size {} m is not a positive number", texelSize);
    if (!(size.x > 0.0f) || !(size.y > 0.0f) || !std::isfinite(size.x) || !std::isfinite(size.y))
        fail("height field: size {} x {} m is not positive", size.x, size.y);
    const double texelsX = std::ceil(double(size.x) / texelSize - 1e-4);
    const double texelsY = std::ceil(double(size.y) / texelSize - 1e-4);
    // 16k x 16k floats is 1 GiB: anything larger is a mistake in the requested resolution.
    if (texelsX > 16384.0 || texelsY > 16384.0)
        fail(
            "height field: {} x {} m at {} m per texel needs {} x {} texels (at most 16384 a side)",
            size.x, size.y, texelSize, texelsX, texelsY);

    HeightField field;
    field.width = std::max(1u, uint32_t(texelsX));
    field.height = std::max(1u, uint32_t(texelsY));
    field.origin = origin;
    field.texelSize = texelSize;

    const Aabb& bounds = rays.scene().bounds;
    const bool empty = !bounds.valid();
    // Below the lowest triangle, so "nothing here" never reads as a surface.
    field.minZ = empty ? -1.0f : bounds.min.z - 1.0f;
    field.heights.assign(size_t(field.width) * field.height, field.minZ);
    if (empty) return field;

    // Rays start above the highest triangle and stop below the lowest one.
    const float top = bounds.max.z + 1.0f;
    const float tfar = top - field.minZ;

    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, field.height), [&](const auto& rows) {
        std::array<vec3, 16> origins;
        std::array<vec3, 16> dirs;
        std::array<RayHit, 16> hits;
        dirs.fill(vec3(0.0f, 0.0f, -1.0f));
        for (uint32_t y = rows.begin(); y != rows.end(); ++y) {
            float* row = &field.heights[size_t(y) * field.width];
            // A row of texels is a coherent packet of parallel rays (Embree's 16-wide path).
            for (uint32_t x0 = 0; x0 < field.width; x0 += 16) {
                const int count = int(std::min<uint32_t>(16, field.width - x0));
                if (wanted) {
                    bool any = false;
                    for (int i = 0; i < count && !any; ++i) any = wanted(int(x0) + i, int(y));
                    if (!any) continue;
                }
                for (int i = 0; i < count; ++i)
                    origins[i] = vec3(field.texelCenter(int(x0) + i, int(y)), top);
                rays.intersect16(count, origins.data(), dirs.data(), 0.0f, tfar, hits.data());
                for (int i = 0; i < count; ++i)
                    if (hits[i].hit()) row[x0 + i] = top - hits[i].t;
            }
        }
    });
    return field;
}

namespace {

// With a 7-tap kernel (radius 3 = 2 sigma) the truncated tails hold ~4.6% of the weight, which
// the normalization puts back.
constexpr float kBlurSigmaTexels = kHeightBlurSigmaTexels;
constexpr int kBlurRadius = 3;

std::array<float, 2 * kBlurRadius + 1> gaussianKernel() {
    std::array<float, 2 * kBlurRadius + 1> w{};
    float sum = 0.0f;
    for (int i = -kBlurRadius; i <= kBlurRadius; ++i) {
        w[i + kBlurRadius] = std::exp(-float(i * i) / (2.0f * kBlurSigmaTexels * kBlurSigmaTexels));
        sum += w[i + kBlurRadius];
    }
    for (float& v : w) v /= sum;
    return w;
}

} // namespace

HeightField blurHeightField7x7(const HeightField& field) {
    HeightField out = field;
    if (field.width == 0 || field.height == 0) return out;
    const auto w = gaussianKernel();
    const int width = int(field.width);
    const int height = int(field.height);
    // Separable: the 2D Gaussian is the product of two 1D ones, so a horizontal pass then a
    // vertical pass equals the full 7x7 kernel. Edges clamp (a constant field stays constant).
    std::vector<float> tmp(field.heights.size());
    tbb::parallel_for(0, height, [&](int y) {
        for (int x = 0; x < width; ++x) {
            float s = 0.0f;
            for (int k = -kBlurRadius; k <= kBlurRadius; ++k)
                s += w[k + kBlurRadius] * field.at(x + k, y);
            tmp[size_t(y) * width + x] = s;
        }
    });
    tbb::parallel_for(0, height, [&](int y) {
        for (int x = 0; x < width; ++x) {
            float s = 0.0f;
            for (int k = -kBlurRadius; k <= kBlurRadius; ++k) {
                int yy = std::clamp(y + k, 0, height - 1);
                s += w[k + kBlurRadius] * tmp[size_t(yy) * width + x];
            }
            out.heights[size_t(y) * width + x] = s;
        }
    });
    return out;
}

HeightField buildRainOcclusion(const RayScene& rays, vec2 origin, vec2 size, float texelSize,
                               const std::function<bool(int x, int y)>& wanted) {
    // The first surface a vertical ray meets from above is where a falling drop stops.
    return buildHeightField(rays, origin, size, texelSize, wanted);
}

} // namespace meridian::scene
