#include "scene/raytrace.h"

#include "core/error.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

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

// One cell's triangles: their indices in the flat scene (the cell's prim IDs index this).
struct CellData {
    const AlphaData* alpha = nullptr;
    std::vector<uint32_t> triangles;  // flat-scene index of each prim ID
    std::vector<uint32_t> worldIndex; // whole-world index of each prim ID (the tie break)
};

// A closest-hit query's own state after Embree's context (its manual: the intersection context
// may be extended by embedding it as the first member): the t and the whole-world index of the
// hit accepted so far, per ray of the query (its id).
struct TieContext {
    RTCIntersectContext base;
    float t[16];
    uint32_t best[16];
    TieContext() {
        rtcInitIntersectContext(&base);
        for (int i = 0; i < 16; ++i) {
            t[i] = INFINITY;
            best[i] = UINT32_MAX;
        }
    }
};

// Whether the alpha cut-out removes the candidate hit `i` of `args` (prim of `cell`).
bool alphaRemoves(const RTCFilterFunctionNArguments* args, const CellData& cell, unsigned int i) {
    if (!cell.alpha || cell.alpha->maskedMaterial.empty()) return false;
    const AlphaData& ad = *cell.alpha;
    const FlatScene& s = *ad.flat;
    const uint32_t prim = cell.triangles[RTCHitN_primID(args->hit, args->N, i)];
    const uint32_t material = s.triangleMaterial[prim];
    if (material >= ad.maskedMaterial.size() || !ad.maskedMaterial[material]) return false;
    const float u = RTCHitN_u(args->hit, args->N, i), v = RTCHitN_v(args->hit, args->N, i);
    const uint32_t* tri = &s.indices[size_t(prim) * 3];
    const vec2 uv = (1.0f - u - v) * s.uvs[tri[0]] + u * s.uvs[tri[1]] + v * s.uvs[tri[2]];
    return !alphaCovers(ad.alpha, material, uv);
}

// Embree calls the filters for every candidate hit whose t is at most the ray's tfar (its
// closest hit so far), in any order the BVH gives; clearing valid[i] makes it ignore the hit and
// go on along the ray (Embree 3 manual, rtcSetGeometryIntersectFilterFunction). The closest-hit
// filter cuts out alpha-masked texels and, of candidates at the t already accepted, keeps the
// smallest whole-world index: the hit is then a function of the triangles the ray meets, not of
// how a BVH orders them (Embree returns the last equal-t candidate it accepts). Embree has set
// the ray's tfar to the candidate's t, so the accepted t is not visible here: a candidate with a
// larger index is refused only when its t equals the accepted one, which the context keeps.

// Whether candidate `i` is a ray within 0.06 degrees of its triangle's plane (|cos| < 1e-3). Such a
// hit's t is the quotient of two rounding errors (a ray in the plane of a wall met it at t = 0,
// 8 m from the triangle) and need not lie in the triangle's bounds, so whether it is found
// depended on whether the BVH reached the triangle before a true hit shortened the ray: the 2 km
// town's crop missed one the whole world found. A true hit lies in its triangle's bounds, which
// every traversal enters before that t.
bool grazing(const RTCFilterFunctionNArguments* args, unsigned int i) {
    const unsigned int n = args->N;
    const vec3 ng(RTCHitN_Ng_x(args->hit, n, i), RTCHitN_Ng_y(args->hit, n, i),
                  RTCHitN_Ng_z(args->hit, n, i));
    const vec3 d(RTCRayN_dir_x(args->ray, n, i), RTCRayN_dir_y(args->ray, n, i),
                 RTCRayN_dir_z(args->ray, n, i));
    const float c = glm::dot(ng, d);
    return !(c * c >= 1e-6f * glm::dot(ng, ng) * glm::dot(d, d));
}

// The two points that grow a cell's bounds (buildCell) are never a hit.
bool boundsPoint(const RTCFilterFunctionNArguments* args, const CellData& cell, unsigned int i) {
    return RTCHitN_primID(args->hit, args->N, i) >= cell.triangles.size();
}

void intersectFilter(const RTCFilterFunctionNArguments* args) {
    const auto* cell = static_cast<const CellData*>(args->geometryUserPtr);
    auto* ctx = reinterpret_cast<TieContext*>(args->context);
    for (unsigned int i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        if (boundsPoint(args, *cell, i) || alphaRemoves(args, *cell, i)) {
            args->valid[i] = 0;
            continue;
        }
        if (grazing(args, i)) {
            args->valid[i] = 0;
            continue;
        }
        const unsigned int lane = RTCRayN_id(args->ray, args->N, i) & 15u;
        float t = RTCRayN_tfar(args->ray, args->N, i);
        if (t == 0.0f) {
            // A ray from a point on a surface meets it at t = -0 as often as +0. After accepting
            // t = -0, Embree offered no further candidate (measured; likely a comparison of the
            // distances' bit patterns, valid for t >= +0 only), so an equal-t hit of a smaller
            // index went unseen in one BVH and not in another (a probe on a building's corner).
            t = 0.0f;
            RTCRayN_tfar(args->ray, args->N, i) = 0.0f;
        }
        const uint32_t index = cell->worldIndex[RTCHitN_primID(args->hit, args->N, i)];
        if (t == ctx->t[lane] && index > ctx->best[lane]) {
            args->valid[i] = 0;
            continue;
        }
        ctx->t[lane] = t;
        ctx->best[lane] = index;
    }
}

void occludedFilter(const RTCFilterFunctionNArguments* args) {
    const auto* cell = static_cast<const CellData*>(args->geometryUserPtr);
    for (unsigned int i = 0; i < args->N; ++i)
        if (args->valid[i] == -1 && (boundsPoint(args, *cell, i) || alphaRemoves(args, *cell, i)))
            args->valid[i] = 0;
}

} // namespace

ivec2 rayCell(const FlatScene& flat, size_t triangle) {
    const uint32_t* tri = &flat.indices[triangle * 3];
    const vec3 c =
        (flat.positions[tri[0]] + flat.positions[tri[1]] + flat.positions[tri[2]]) / 3.0f;
    const float x = std::floor(c.x / kRayCellSize), y = std::floor(c.y / kRayCellSize);
    // A cell index per axis in int range (a world of +-64 km at 64 m cells is +-1,000).
    return ivec2(int(std::clamp(x, -1e6f, 1e6f)), int(std::clamp(y, -1e6f, 1e6f)));
}

struct RayScene::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::vector<RTCScene> cellScenes;
    std::vector<CellData> cells;
    AlphaData alphaData;
};

bool RayScene::hasAlphaMasks() const {
    return !impl_->alphaData.maskedMaterial.empty();
}

namespace {

// The alpha-masked materials of `from` and their base-colour textures, into `ad`.
void copyAlphaMasks(const World& from, AlphaData& ad) {
    bool any = false;
    for (const Material& m : from.materials) any = any || m.alphaCutoff > 0.0f;
    if (!any) return;
    ad.alpha.materials = from.materials;
    ad.alpha.textures.resize(from.textures.size());
    ad.maskedMaterial.assign(from.materials.size(), 0);
    for (size_t i = 0; i < from.materials.size(); ++i) {
        const Material& m = from.materials[i];
        if (!(m.alphaCutoff > 0.0f)) continue;
        ad.maskedMaterial[i] = 1;
        if (m.baseColorTexture >= 0 && size_t(m.baseColorTexture) < from.textures.size())
            ad.alpha.textures[size_t(m.baseColorTexture)] =
                from.textures[size_t(m.baseColorTexture)];
    }
}

// The triangles of each cell, cells in (y, x) order and triangles in the flat scene's order.
std::vector<std::vector<uint32_t>> cellTriangles(const FlatScene& scene) {
    const size_t triangles = scene.indices.size() / 3;
    std::vector<std::pair<ivec2, uint32_t>> keyed(triangles);
    for (size_t t = 0; t < triangles; ++t) keyed[t] = {rayCell(scene, t), uint32_t(t)};
    std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
        return a.first.y != b.first.y ? a.first.y < b.first.y : a.first.x < b.first.x;
    });
    std::vector<std::vector<uint32_t>> out;
    for (size_t k = 0; k < keyed.size(); ++k) {
        if (k == 0 || keyed[k].first != keyed[k - 1].first) out.emplace_back();
        out.back().push_back(keyed[k].second);
    }
    return out;
}

// One cell's Embree scene: its triangles with their vertices compacted in order of first use
// (the same bytes for the same cell of a crop and of the whole world, so the same BVH).
RTCScene buildCell(RTCDevice device, const FlatScene& scene, CellData& cell) {
    RTCScene cs = rtcNewScene(device);
    rtcSetSceneFlags(cs, RTC_SCENE_FLAG_ROBUST);
    std::vector<uint32_t> remap;
    std::vector<vec3> positions;
    std::vector<uint32_t> indices;
    std::unordered_map<uint32_t, uint32_t> local;
    for (uint32_t t : cell.triangles)
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = scene.indices[size_t(t) * 3 + size_t(k)];
            auto [it, fresh] = local.try_emplace(v, uint32_t(positions.size()));
            if (fresh) positions.push_back(scene.positions[v]);
            indices.push_back(it->second);
        }
    // Embree's top-level traversal of instances is not its robust one: a ray that lies in the
    // plane of a cell's box face (a vertical ray on the town's metre grid, where the cell's
    // triangles end) can be culled by rounding, and the street under it was missed
    // (Town.OverhangsCoverOpenGround). Two degenerate triangles (three equal vertices: never a
    // hit, and the filters refuse them) at the corners of the cell's bounds grown by 1 cm move
    // its box faces off the grid of the geometry.
    Aabb box;
    for (const vec3& p : positions) box.extend(p);
    const uint32_t grown = uint32_t(positions.size());
    positions.push_back(box.min - vec3(0.01f));
    positions.push_back(box.max + vec3(0.01f));
    for (uint32_t k = 0; k < 2; ++k)
        for (int j = 0; j < 3; ++j) indices.push_back(grown + k);
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // Embree's vertex buffer needs slack after the last vertex for its SIMD loads: one more.
    float* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                sizeof(float) * 3, positions.size() + 1));
    for (size_t i = 0; i < positions.size(); ++i) {
        vertices[3 * i + 0] = positions[i].x;
        vertices[3 * i + 1] = positions[i].y;
        vertices[3 * i + 2] = positions[i].z;
    }
    uint32_t* ib = static_cast<uint32_t*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                sizeof(uint32_t) * 3, indices.size() / 3));
    std::copy(indices.begin(), indices.end(), ib);
    rtcSetGeometryUserData(geom, &cell);
    rtcSetGeometryIntersectFilterFunction(geom, intersectFilter);
    rtcSetGeometryOccludedFilterFunction(geom, occludedFilter);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(cs, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(cs);
    return cs;
}

} // namespace

RayScene::RayScene(const FlatScene& scene, const World* alphaFrom)
    : scene_(&scene), impl_(std::make_unique<Impl>()) {
    AlphaData& ad = impl_->alphaData;
    ad.flat = &scene;
    if (alphaFrom) copyAlphaMasks(*alphaFrom, ad);
    impl_->device = rtcNewDevice(nullptr);
    if (!impl_->device)
        fail("Embree: rtcNewDevice failed (error {})",
             static_cast<int>(rtcGetDeviceError(nullptr)));
    rtcSetDeviceErrorFunction(impl_->device, embreeError, nullptr);
    impl_->scene = rtcNewScene(impl_->device);
    rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);

    std::vector<std::vector<uint32_t>> groups = cellTriangles(scene);
    impl_->cells.resize(groups.size());
    for (size_t c = 0; c < groups.size(); ++c) {
        CellData& cell = impl_->cells[c];
        cell.alpha = &ad;
        cell.triangles = std::move(groups[c]);
        cell.worldIndex.resize(cell.triangles.size());
        for (size_t k = 0; k < cell.triangles.size(); ++k)
            cell.worldIndex[k] = scene.worldTriangle.empty()
                                     ? cell.triangles[k]
                                     : scene.worldTriangle[cell.triangles[k]];
        const RTCScene cs = buildCell(impl_->device, scene, cell);
        impl_->cellScenes.push_back(cs);
        // The instance has the identity transform: Embree's world-to-object transform of the ray
        // multiplies by 1 and adds 0, which leaves it bit for bit.
        RTCGeometry inst = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_INSTANCE);
        rtcSetGeometryInstancedScene(inst, cs);
        const float identity[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
        rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, identity);
        rtcCommitGeometry(inst);
        rtcAttachGeometryByID(impl_->scene, inst, unsigned(c));
        rtcReleaseGeometry(inst);
    }
    rtcCommitScene(impl_->scene);
}

RayScene::~RayScene() {
    if (impl_->scene) rtcReleaseScene(impl_->scene);
    for (RTCScene cs : impl_->cellScenes) rtcReleaseScene(cs);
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
    TieContext context;
    RTCRayHit rh;
    fillRay(rh.ray, origin, dir, tnear, tfar);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(impl_->scene, &context.base, &rh);
    RayHit hit;
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
    hit.t = rh.ray.tfar;
    hit.triangle = impl_->cells[rh.hit.instID[0]].triangles[rh.hit.primID];
    hit.u = rh.hit.u;
    hit.v = rh.hit.v;
    // Embree's Ng points out of the front face of a counter-clockwise triangle (its manual,
    // RTC_GEOMETRY_TYPE_TRIANGLE), the same convention as our meshes; for an instance it is in
    // the object space, here the world's (identity transforms).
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
    for (int i = 0; i < count; ++i) hits[i] = intersect(origins[i], dirs[i], tnear, tfar);
}

void RayScene::occluded16(int count, const vec3* origins, const vec3* dirs, float tnear, float tfar,
                          bool* blocked) const {
    for (int i = 0; i < count; ++i) blocked[i] = occluded(origins[i], dirs[i], tnear, tfar);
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
