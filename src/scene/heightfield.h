// The top-down view of a world: highest surface per texel, and the textures derived from it —
// world AO (the top-down depth blurred by a 7x7 Gaussian) and the rain-occlusion map.
// docs/heightfield.md documents both. Implemented in scene/heightfield.cpp.
#pragma once

#include "core/heightfield.h"
#include "scene/raytrace.h"

#include <functional>
#include <vector>

namespace meridian::scene {

// Casts one ray straight down per texel centre from above the world (Embree).
// `wanted`, when given, says which texels to trace (a shard traces those of its own sectors,
// docs/baker.md): the others keep minZ. Texels are traced in the same 16-ray packets either way,
// so a traced texel has the value of a full build.
HeightField buildHeightField(const RayScene& rays, vec2 origin, vec2 size, float texelSize,
                             const std::function<bool(int x, int y)>& wanted = {});

// Standard deviation of the world-AO blur in texels (7 taps = radius 3 = 2 sigma), see
// docs/heightfield.md.
inline constexpr float kHeightBlurSigmaTexels = 1.5f;

// The world-AO source: the height field blurred with a normalized 7x7 Gaussian (sigma documented),
// the "blurred top-down depth" from which the renderer estimates occluder height.
HeightField blurHeightField7x7(const HeightField& field);

// Rain occlusion: for each texel, the height of the highest surface. Rain falls straight down (wind
// tilt is handled by the sampler), so a drop at (x, y, z) is occluded when z < occluder height -
// eps. It is the unblurred height field; kept as its own function so the policy lives in one place.
HeightField buildRainOcclusion(const RayScene& rays, vec2 origin, vec2 size, float texelSize,
                               const std::function<bool(int x, int y)>& wanted = {});

} // namespace meridian::scene
