// KHR_draco_mesh_compression (issue 14 item 4): a file this test encodes with Debian's libdraco
// (a bumpy grid whose normals and texture coordinates are functions of the position, so the
// check does not depend on the order Draco gives the points back), Debian's Draco-compressed
// 2CylinderEngine from assimp-testmodels against its uncompressed twin, and a damaged bitstream.
#include "core/error.h"
#include "core/file.h"
#include "scene/scene.h"
#include "support/cli.h"

#include <draco/compression/encode.h>
#include <draco/mesh/triangle_soup_mesh_builder.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace meridian {

using scene::loadGltf;

namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;

const fs::path kAssimp = "/usr/share/assimp/models/glTF2";

// The grid, in glTF axes (Y up): height, normal and uv as functions of (x, z).
float height(float x, float z) {
    return 0.3f * std::sin(x) * std::cos(0.5f * z);
}
vec3 gridNormal(float x, float z) {
    const float dx = 0.3f * std::cos(x) * std::cos(0.5f * z);
    const float dz = -0.15f * std::sin(x) * std::sin(0.5f * z);
    return glm::normalize(vec3(-dx, 1.0f, -dz));
}
vec2 gridUv(float x, float z) {
    return vec2(x / 8.0f, 1.0f - z / 8.0f);
}

struct Encoded {
    std::vector<uint8_t> draco;
    int position = -1, normal = -1, uv = -1; // Draco unique ids
    int faces = 0;
};

// An 8 x 8 grid of quads (128 triangles) over [0, 8]², lossless (no quantization).
Encoded encodeGrid() {
    constexpr int kSide = 8;
    draco::TriangleSoupMeshBuilder b;
    b.Start(kSide * kSide * 2);
    const int pos = b.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
    const int nrm = b.AddAttribute(draco::GeometryAttribute::NORMAL, 3, draco::DT_FLOAT32);
    const int tex = b.AddAttribute(draco::GeometryAttribute::TEX_COORD, 2, draco::DT_FLOAT32);
    int face = 0;
    auto corner = [](float x, float z) { return vec3(x, height(x, z), z); };
    auto addFace = [&](vec3 a, vec3 c, vec3 d) {
        const draco::FaceIndex f(uint32_t(face++));
        b.SetAttributeValuesForFace(pos, f, &a, &c, &d);
        const vec3 na = gridNormal(a.x, a.z), nc = gridNormal(c.x, c.z), nd = gridNormal(d.x, d.z);
        b.SetAttributeValuesForFace(nrm, f, &na, &nc, &nd);
        const vec2 ua = gridUv(a.x, a.z), uc = gridUv(c.x, c.z), ud = gridUv(d.x, d.z);
        b.SetAttributeValuesForFace(tex, f, &ua, &uc, &ud);
    };
    for (int j = 0; j < kSide; ++j)
        for (int i = 0; i < kSide; ++i) {
            const float x = float(i), z = float(j);
            // Counter-clockwise seen from +Y.
            addFace(corner(x, z), corner(x, z + 1), corner(x + 1, z + 1));
            addFace(corner(x, z), corner(x + 1, z + 1), corner(x + 1, z));
        }
    std::unique_ptr<draco::Mesh> mesh = b.Finalize();
    EXPECT_TRUE(mesh);
    draco::Encoder encoder;
    draco::EncoderBuffer out;
    const draco::Status st = encoder.EncodeMeshToBuffer(*mesh, &out);
    EXPECT_TRUE(st.ok()) << st.error_msg_string();
    Encoded e;
    e.draco.assign(out.data(), out.data() + out.size());
    e.position = int(mesh->attribute(pos)->unique_id());
    e.normal = int(mesh->attribute(nrm)->unique_id());
    e.uv = int(mesh->attribute(tex)->unique_id());
    e.faces = int(mesh->num_faces());
    return e;
}

// A .gltf with an external .bin holding only the Draco data; the accessors describe the decoded
// data and have no buffer view (as the extension specifies).
void writeGltf(const fs::path& dir, const Encoded& e) {
    writeFileAtomic(dir / "grid.bin", e.draco);
    const size_t points = size_t(e.faces) * 3; // at most: the accessors' count is informative
    nlohmann::json j = {
        {"asset", {{"version", "2.0"}}},
        {"extensionsUsed", {"KHR_draco_mesh_compression"}},
        {"extensionsRequired", {"KHR_draco_mesh_compression"}},
        {"buffers", {{{"byteLength", e.draco.size()}, {"uri", "grid.bin"}}}},
        {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", e.draco.size()}}}},
        {"accessors",
         {{{"componentType", 5126},
           {"count", points},
           {"type", "VEC3"},
           {"min", {0, -1, 0}},
           {"max", {8, 1, 8}}},
          {{"componentType", 5126}, {"count", points}, {"type", "VEC3"}},
          {{"componentType", 5126}, {"count", points}, {"type", "VEC2"}},
          {{"componentType", 5125}, {"count", e.faces * 3}, {"type", "SCALAR"}}}},
        {"meshes",
         {{{"primitives",
            {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}}},
              {"indices", 3},
              {"extensions",
               {{"KHR_draco_mesh_compression",
                 {{"bufferView", 0},
                  {"attributes",
                   {{"POSITION", e.position},
                    {"NORMAL", e.normal},
                    {"TEXCOORD_0", e.uv}}}}}}}}}}}}},
        {"nodes", {{{"mesh", 0}}}},
        {"scenes", {{{"nodes", {0}}}}},
        {"scene", 0}};
    writeFileAtomic(dir / "grid.gltf", j.dump(1));
}

TEST(GltfDraco, AFileEncodedHereLoadsWithItsPositionsNormalsAndUvs) {
    const fs::path dir = test::testOutDir("gltf_draco");
    const Encoded e = encodeGrid();
    ASSERT_FALSE(e.draco.empty());
    writeGltf(dir, e);
    const World w = loadGltf(dir / "grid.gltf");
    ASSERT_EQ(w.meshes.size(), 1u);
    const Mesh& m = w.meshes[0];
    EXPECT_EQ(m.indices.size(), 128u * 3);
    EXPECT_EQ(w.triangleCount(), 128u);
    ASSERT_EQ(m.normals.size(), m.positions.size());
    ASSERT_EQ(m.uvs.size(), m.positions.size());
    // Lossless: every vertex (Meridian axes: glTF (x, y, z) -> (x, -z, y)) has the normal and uv
    // of its grid point; the 81 grid points are all there.
    std::set<std::pair<int, int>> seen;
    for (size_t v = 0; v < m.positions.size(); ++v) {
        const vec3 p = m.positions[v];
        const float x = p.x, z = -p.y;
        EXPECT_NEAR(p.z, height(x, z), 1e-6f);
        EXPECT_NEAR(x, std::round(x), 1e-6f);
        EXPECT_NEAR(z, std::round(z), 1e-6f);
        const vec3 n = gridNormal(x, z);
        EXPECT_NEAR(m.normals[v].x, n.x, 1e-5f);
        EXPECT_NEAR(m.normals[v].y, -n.z, 1e-5f);
        EXPECT_NEAR(m.normals[v].z, n.y, 1e-5f);
        EXPECT_NEAR(m.uvs[v].x, gridUv(x, z).x, 1e-6f);
        EXPECT_NEAR(m.uvs[v].y, gridUv(x, z).y, 1e-6f);
        seen.insert({int(std::round(x)), int(std::round(z))});
    }
    EXPECT_EQ(seen.size(), 81u);
    // Every triangle faces up (Draco keeps the winding) and the areas sum to the surface's.
    double area = 0.0;
    for (size_t t = 0; t < m.indices.size(); t += 3) {
        const vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]],
                   c = m.positions[m.indices[t + 2]];
        const vec3 n = glm::cross(b - a, c - a);
        EXPECT_GT(n.z, 0.0f);
        area += 0.5 * glm::length(n);
    }
    EXPECT_GT(area, 64.0);
    EXPECT_LT(area, 64.0 * 1.2);
}

TEST(GltfDraco, DamagedBitstreamIsAClearError) {
    const fs::path dir = test::testOutDir("gltf_draco");
    Encoded e = encodeGrid();
    for (size_t i = 0; i < e.draco.size(); i += 2) e.draco[i] ^= 0x5a;
    writeGltf(dir, e);
    try {
        loadGltf(dir / "grid.gltf");
        FAIL() << "a damaged Draco bitstream loaded";
    } catch (const Error& err) {
        EXPECT_THAT(err.what(), HasSubstr("grid.gltf"));
        EXPECT_THAT(err.what(), HasSubstr("KHR_draco_mesh_compression"));
    }
}

// Debian's Draco sample against the same model uncompressed (decoded through accessors): the
// same meshes, instances and bounds (Draco quantizes positions: within 0.1 % of the extent).
TEST(GltfDraco, DebianSampleMatchesItsUncompressedTwin) {
    const fs::path draco = kAssimp / "draco/2CylinderEngine.gltf";
    const fs::path plain = kAssimp / "2CylinderEngine-glTF-Binary/2CylinderEngine.glb";
    ASSERT_TRUE(fs::exists(draco)) << draco << " is missing: install assimp-testmodels";
    const World a = loadGltf(draco);
    const World b = loadGltf(plain);
    EXPECT_EQ(a.meshes.size(), b.meshes.size());
    EXPECT_EQ(a.instances.size(), b.instances.size());
    const Aabb ba = a.bounds(), bb = b.bounds();
    ASSERT_TRUE(ba.valid());
    const float tol = 1e-3f * glm::length(bb.extent());
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(ba.min[k], bb.min[k], tol);
        EXPECT_NEAR(ba.max[k], bb.max[k], tol);
    }
    EXPECT_GT(a.triangleCount(), 0.9 * double(b.triangleCount()));
    EXPECT_LT(a.triangleCount(), 1.1 * double(b.triangleCount()));
}

} // namespace
} // namespace meridian
