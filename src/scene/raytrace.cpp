#include "scene/raytrace.h"

#include "core/error.h"

#include <embree3/rtcore.h>

#include <cmath>

namespace meridian::scene {

namespace {

void embreeError(void*, RTCError code, const char* message) {
    // Embree reports configuration and memory errors here; they are fatal to the build.
    if (code != RTC_ERROR_NONE)
        fail("Embree error {}: {}", static_cast<int>(code), message ? message : "");
}

} // namespace

namespace {

// Alpha cut-out: the masked materials and their base-colour textures (the others left empty).
struct AlphaData {
    World alpha;
    std::vector<uint8_t> maskedMaterial; // per material: 1 when alpha-masked
    const FlatScene* flat = nullptr;
};

// Embree calls this for every candidate hit of the geometry (closest-hit and any-hit queries);
// clearing valid[i] makes it ignore the hit and go on along the ray (Embree 3 manual,
// rtcSetGeometryIntersectFilterFunction).
void alphaFilter(const RTCFilterFunctionNArguments* args) {
    const auto* impl = static_cast<const AlphaData*>(args->geometryUserPtr);
    const FlatScene& s = *impl->flat;
    for (unsigned int i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        const uint32_t prim = RTCHitN_primID(args->hit, args->N, i);
        const uint32_t material = s.triangleMaterial[prim];
        if (material >= impl->maskedMaterial.size() || !impl->maskedMaterial[material]) continue;
        const float u = RTCHitN_u(args->hit, args->N, i), v = RTCHitN_v(args->hit, args->N, i);
        const uint32_t* tri = &s.indices[size_t(prim) * 3];
        const vec2 uv = (1.0f - u - v) * s.uvs[tri[0]] + u * s.uvs[tri[1]] + v * s.uvs[tri[2]];
        if (!alphaCovers(impl->alpha, material, uv)) args->valid[i] = 0;
    }
}

} // namespace

struct RayScene::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    AlphaData alphaData;
};

bool RayScene::hasAlphaMasks() const {
    return !impl_->alphaData.maskedMaterial.empty();
}

RayScene::RayScene(const FlatScene& scene, const World* alphaFrom)
    : scene_(&scene), impl_(std::make_unique<Impl>()) {
    AlphaData& ad = impl_->alphaData;
    ad.flat = &scene;
    if (alphaFrom) {
        bool any = false;
        for (const Material& m : alphaFrom->materials) any = any || m.alphaCutoff > 0.0f;
        if (any) {
            ad.alpha.materials = alphaFrom->materials;
            ad.alpha.textures.resize(alphaFrom->textures.size());
            ad.maskedMaterial.assign(alphaFrom->materials.size(), 0);
            for (size_t i = 0; i < alphaFrom->materials.size(); ++i) {
                const Material& m = alphaFrom->materials[i];
                if (!(m.alphaCutoff > 0.0f)) continue;
                ad.maskedMaterial[i] = 1;
                if (m.baseColorTexture >= 0 &&
                    size_t(m.baseColorTexture) < alphaFrom->textures.size())
                    ad.alpha.textures[size_t(m.baseColorTexture)] =
                        alphaFrom->textures[size_t(m.baseColorTexture)];
            }
        }
    }
    impl_->device = rtcNewDevice(nullptr);
    if (!impl_->device)
        fail("Embree: rtcNewDevice failed (error {})",
             static_cast<int>(rtcGetDeviceError(nullptr)));
    rtcSetDeviceErrorFunction(impl_->device, embreeError, nullptr);
    impl_->scene = rtcNewScene(impl_->device);
    rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
    rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);

    const size_t triangles = scene.indices.size() / 3;
    if (triangles > 0) {
        RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
        // Shared buffers: Embree reads our arrays in place (vertex buffer needs 16 bytes of slack
        // after the last vertex for SSE loads, so a copy with padding is made).
        float* vertices = static_cast<float*>(
            rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                    sizeof(float) * 3, scene.positions.size() + 1));
        for (size_t i = 0; i < scene.positions.size(); ++i) {
            vertices[3 * i + 0] = scene.positions[i].x;
            vertices[3 * i + 1] = scene.positions[i].y;
            vertices[3 * i + 2] = scene.positions[i].z;
        }
        uint32_t* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
            geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, sizeof(uint32_t) * 3, triangles));
        std::copy(scene.indices.begin(), scene.indices.end(), indices);
        if (!ad.maskedMaterial.empty()) {
            rtcSetGeometryUserData(geom, &ad);
            rtcSetGeometryIntersectFilterFunction(geom, alphaFilter);
            rtcSetGeometryOccludedFilterFunction(geom, alphaFilter);
        }
        rtcCommitGeometry(geom);
        rtcAttachGeometry(impl_->scene, geom);
        rtcReleaseGeometry(geom);
    }
    rtcCommitScene(impl_->scene);
}

RayScene::~RayScene() {
    if (impl_->scene) rtcReleaseScene(impl_->scene);
    if (impl_->device) rtcReleaseDevice(impl_->device);
}

namespace {

void fillRay(RTCRay& ray, vec3 o, vec3 d, float tnear, float tfar) {
    ray.org_x = o.x;
    ray.org_y = o.y;
    ray.org_z = o.z;
    ray.dir_x = d.x;
    ray.dir_y = d.y;
    ray.dir_z = d.z;
    ray.tnear = tnear;
    ray.tfar = tfar;
    ray.time = 0.0f;
    ray.mask = 0xFFFFFFFFu;
    ray.id = 0;
    ray.flags = 0;
}

} // namespace

RayHit RayScene::intersect(vec3 origin, vec3 dir, float tnear, float tfar) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh;
    fillRay(rh.ray, origin, dir, tnear, tfar);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(impl_->scene, &context, &rh);
    RayHit hit;
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
    hit.t = rh.ray.tfar;
    hit.triangle = rh.hit.primID;
    hit.u = rh.hit.u;
    hit.v = rh.hit.v;
    // Embree's Ng points out of the front face of a counter-clockwise triangle (its manual,
    // RTC_GEOMETRY_TYPE_TRIANGLE), the same convention as our meshes.
    vec3 ng(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
    float len = glm::length(ng);
    hit.geometricNormal = len > 0.0f ? ng / len : vec3(0, 0, 1);
    return hit;
}

bool RayScene::occluded(vec3 origin, vec3 dir, float tnear, float tfar) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay ray;
    fillRay(ray, origin, dir, tnear, tfar);
    rtcOccluded1(impl_->scene, &context, &ray);
    return ray.tfar < 0.0f; // Embree sets tfar to -inf on a hit
}

void RayScene::intersect16(int count, const vec3* origins, const vec3* dirs, float tnear,
                           float tfar, RayHit* hits) const {
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    for (int i = 0; i < 16; ++i) {
        valid[i] = i < count ? -1 : 0;
        vec3 o = i < count ? origins[i] : vec3(0.0f);
        vec3 d = i < count ? dirs[i] : vec3(0, 0, 1);
        rh.ray.org_x[i] = o.x;
        rh.ray.org_y[i] = o.y;
        rh.ray.org_z[i] = o.z;
        rh.ray.dir_x[i] = d.x;
        rh.ray.dir_y[i] = d.y;
        rh.ray.dir_z[i] = d.z;
        rh.ray.tnear[i] = tnear;
        rh.ray.tfar[i] = tfar;
        rh.ray.time[i] = 0.0f;
        rh.ray.mask[i] = 0xFFFFFFFFu;
        rh.ray.id[i] = i;
        rh.ray.flags[i] = 0;
        rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    rtcIntersect16(valid, impl_->scene, &context, &rh);
    for (int i = 0; i < count; ++i) {
        RayHit hit;
        if (rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID) {
            hit.t = rh.ray.tfar[i];
            hit.triangle = rh.hit.primID[i];
            hit.u = rh.hit.u[i];
            hit.v = rh.hit.v[i];
            vec3 ng(rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]);
            float len = glm::length(ng);
            hit.geometricNormal = len > 0.0f ? ng / len : vec3(0, 0, 1);
        }
        hits[i] = hit;
    }
}

void RayScene::occluded16(int count, const vec3* origins, const vec3* dirs, float tnear, float tfar,
                          bool* blocked) const {
    alignas(64) RTCRay16 ray;
    alignas(64) int valid[16];
    for (int i = 0; i < 16; ++i) {
        valid[i] = i < count ? -1 : 0;
        vec3 o = i < count ? origins[i] : vec3(0.0f);
        vec3 d = i < count ? dirs[i] : vec3(0, 0, 1);
        ray.org_x[i] = o.x;
        ray.org_y[i] = o.y;
        ray.org_z[i] = o.z;
        ray.dir_x[i] = d.x;
        ray.dir_y[i] = d.y;
        ray.dir_z[i] = d.z;
        ray.tnear[i] = tnear;
        ray.tfar[i] = tfar;
        ray.time[i] = 0.0f;
        ray.mask[i] = 0xFFFFFFFFu;
        ray.id[i] = i;
        ray.flags[i] = 0;
    }
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    rtcOccluded16(valid, impl_->scene, &context, &ray);
    for (int i = 0; i < count; ++i) blocked[i] = ray.tfar[i] < 0.0f;
}

vec3 RayScene::shadingNormal(const RayHit& hit) const {
    const FlatScene& s = *scene_;
    const uint32_t* tri = &s.indices[size_t(hit.triangle) * 3];
    vec3 n = (1.0f - hit.u - hit.v) * s.normals[tri[0]] + hit.u * s.normals[tri[1]] +
             hit.v * s.normals[tri[2]];
    float len = glm::length(n);
    return len > 0.0f ? n / len : hit.geometricNormal;
}

vec2 RayScene::uv(const RayHit& hit) const {
    const FlatScene& s = *scene_;
    const uint32_t* tri = &s.indices[size_t(hit.triangle) * 3];
    return (1.0f - hit.u - hit.v) * s.uvs[tri[0]] + hit.u * s.uvs[tri[1]] + hit.v * s.uvs[tri[2]];
}

} // namespace meridian::scene
