// Sky light: a 6-colour ambient cube sampled by the surface normal. C++ and GLSL both compile this
// file (shaders/shared/common.h); docs/renderer.md documents the sky model.
//
// The model (Mitchell, McTaggart, Green, "Shading in Valve's Source Engine", SIGGRAPH 2006 course,
// section 3.1 "ambient cube"): the sky irradiance that a surface with unit normal n receives is a
// blend of six colours, one per axis direction, weighted by the squared normal components:
//
//     E_sky(n) = n.x^2 * C[n.x >= 0 ? +X : -X] + n.y^2 * C[n.y >= 0 ? +Y : -Y]
//              + n.z^2 * C[n.z >= 0 ? +Z : -Z]
//
// Because n.x^2 + n.y^2 + n.z^2 = 1 the weights sum to one; a normal along an axis returns that
// axis's colour exactly. The six colours are irradiance (linear RGB, the same units as the main
// light's colour * intensity) on a surface facing +X (east), -X, +Y (north), -Y, +Z (up) and -Z
// (down); they come from the weather preset's curves for the hour (core/weather.h). The -Z colour
// is what the open sky gives a surface facing down: close to zero, since the ground bounce is the
// probes' job, not the sky's.
#ifndef MERIDIAN_SHARED_SKY_H
#define MERIDIAN_SHARED_SKY_H

#include "common.h"

MERIDIAN_SHARED_BEGIN

// The six faces of the ambient cube, in the order the colour arrays and uniforms use.
SHARED_CONST int kSkyCubePosX = 0;
SHARED_CONST int kSkyCubeNegX = 1;
SHARED_CONST int kSkyCubePosY = 2;
SHARED_CONST int kSkyCubeNegY = 3;
SHARED_CONST int kSkyCubePosZ = 4;
SHARED_CONST int kSkyCubeNegZ = 5;

// Sky irradiance for unit normal n from the six cube colours (+X, -X, +Y, -Y, +Z, -Z).
SHARED_FN vec3 skyAmbientCube(vec3 n, vec3 posX, vec3 negX, vec3 posY, vec3 negY, vec3 posZ,
                              vec3 negZ) {
    vec3 n2 = n * n;
    vec3 cx = n.x >= 0.0 ? posX : negX;
    vec3 cy = n.y >= 0.0 ? posY : negY;
    vec3 cz = n.z >= 0.0 ? posZ : negZ;
    return n2.x * cx + n2.y * cy + n2.z * cz;
}

MERIDIAN_SHARED_END

#endif
