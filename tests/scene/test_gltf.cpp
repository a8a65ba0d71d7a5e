// glTF 2.0 loading and saving: real sample files (Debian's assimp-testmodels), the axis change,
// every malformed file in tests/data/gltf/ (one clear error, never a crash), and round trips.
#include "core/error.h"
#include "core/file.h"
#include "scene/scene.h"
#include "support/cli.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>

namespace meridian {

using scene::generateTown;
using scene::loadGltf;
using scene::loadGltfFromMemory;
using scene::saveGltf;
using scene::TownParams;

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const fs::path kAssimp = "/usr/share/assimp/models/glTF2";

fs::path gltfData(const std::string& name) {
    return test::testDataDir() / "gltf" / name;
}

// Skips nothing silently: the samples are a declared test dependency (docs/design.md,
// "Dependencies").
fs::path sample(const std::string& relative) {
    fs::path p = kAssimp / relative;
    EXPECT_TRUE(fs::exists(p)) << p << " is missing: install assimp-testmodels";
    return p;
}

void expectNear(const vec3& a, const vec3& b, float tol = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

// The message of the Error that loading `path` throws ("" if it loads).
std::string loadError(const fs::path& path) {
    try {
        loadGltf(path);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

// Loads while capturing stderr, where logWarn writes.
World loadCapturing(const fs::path& path, std::string& warnings) {
    testing::internal::CaptureStderr();
    try {
        World w = loadGltf(path);
        warnings = testing::internal::GetCapturedStderr();
        return w;
    } catch (...) {
        warnings = testing::internal::GetCapturedStderr();
        throw;
    }
}

size_t occurrences(const std::string& text, const std::string& what) {
    size_t n = 0;
    for (size_t pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1))
        ++n;
    return n;
}

// ---- real files -----------------------------------------------------------------------------

void expectBoxTextured(const World& w) {
    // BoxTextured: one mesh of 12 triangles, one material, one texture (CesiumLogoFlat.png,
    // 211x211), one node with the mesh under a rotated root.
    EXPECT_EQ(w.triangleCount(), 12u);
    EXPECT_EQ(w.meshes.size(), 1u);
    EXPECT_EQ(w.instances.size(), 1u);
    ASSERT_EQ(w.materials.size(), 1u);
    ASSERT_EQ(w.textures.size(), 1u);
    EXPECT_EQ(w.materials[0].baseColorTexture, 0);
    EXPECT_EQ(w.textures[0].width, 211u);
    EXPECT_EQ(w.textures[0].height, 211u);
    EXPECT_TRUE(w.textures[0].srgb);
    EXPECT_EQ(w.textures[0].rgba.size(), 211u * 211u * 4u);
    EXPECT_TRUE(w.lights.empty());
    const Aabb box = w.bounds();
    expectNear(box.min, vec3(-0.5f));
    expectNear(box.max, vec3(0.5f));
    const Mesh& mesh = w.meshes[0];
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    ASSERT_EQ(mesh.tangents.size(), mesh.positions.size()); // generated: the file has none
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        EXPECT_NEAR(glm::length(mesh.normals[i]), 1.0f, 1e-5f);
        EXPECT_NEAR(glm::dot(vec3(mesh.tangents[i]), mesh.normals[i]), 0.0f, 1e-5f);
        EXPECT_EQ(std::fabs(mesh.tangents[i].w), 1.0f);
    }
}

TEST(Gltf, BoxTexturedWithExternalBufferAndImage) {
    World w = loadGltf(sample("BoxTextured-glTF/BoxTextured.gltf"));
    expectBoxTextured(w);
    EXPECT_EQ(w.identity.kind, "gltf");
}

TEST(Gltf, BoxTexturedBinaryAndEmbeddedMatchTheExternalOne) {
    World ext = loadGltf(sample("BoxTextured-glTF/BoxTextured.gltf"));
    World glb = loadGltf(sample("BoxTextured-glTF-Binary/BoxTextured.glb"));
    World emb = loadGltf(sample("BoxTextured-glTF-Embedded/BoxTextured.gltf"));
    expectBoxTextured(glb);
    expectBoxTextured(emb);
    EXPECT_EQ(glb.textures[0].rgba, ext.textures[0].rgba);
    EXPECT_EQ(emb.textures[0].rgba, ext.textures[0].rgba);
    EXPECT_EQ(glb.meshes[0].positions, ext.meshes[0].positions);
}

TEST(Gltf, TwoCylinderEngineHierarchy) {
    // 29 meshes with 34 primitives, 34 materials, 82 nodes; the default scene instances 115
    // primitives (one World instance per primitive) with 121496 triangles, of which 11160 have
    // exactly zero area (10419 in the meshes, counted independently from the file's buffers in
    // double precision) and are dropped: 110336 remain.
    std::string warnings;
    World w = loadCapturing(sample("2CylinderEngine-glTF-Binary/2CylinderEngine.glb"), warnings);
    EXPECT_EQ(w.materials.size(), 34u);
    EXPECT_EQ(w.meshes.size(), 34u);
    EXPECT_EQ(w.instances.size(), 115u);
    EXPECT_EQ(w.triangleCount(), 110336u);
    EXPECT_EQ(occurrences(warnings, "dropped 10419 degenerate (zero-area) triangles"), 1u)
        << warnings;
    EXPECT_TRUE(w.textures.empty());
    EXPECT_TRUE(w.bounds().valid());
}

TEST(Gltf, UnsupportedFeaturesAreWarnedOnceEach) {
    std::string warnings;
    World morph = loadCapturing(
        sample("glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf"), warnings);
    EXPECT_EQ(morph.triangleCount(), 12u);
    EXPECT_EQ(occurrences(warnings, "animations are not supported"), 1u) << warnings;
    EXPECT_EQ(occurrences(warnings, "morph targets are not supported"), 1u) << warnings;

    World skin = loadCapturing(sample("simple_skin/simple_skin.gltf"), warnings);
    EXPECT_EQ(skin.triangleCount(), 8u);
    EXPECT_EQ(occurrences(warnings, "skins are not supported"), 1u) << warnings;

    // 6 materials use KHR_texture_transform, which is honoured: no warning.
    World tt = loadCapturing(sample("textureTransform/TextureTransformTest.gltf"), warnings);
    EXPECT_EQ(tt.materials.size(), 9u);
    EXPECT_EQ(tt.instances.size(), 12u);
    EXPECT_EQ(occurrences(warnings, "KHR_texture_transform"), 0u) << warnings;

    World cams = loadCapturing(sample("cameras/Cameras.gltf"), warnings);
    EXPECT_EQ(cams.triangleCount(), 2u);
    EXPECT_EQ(occurrences(warnings, "cameras are not supported"), 1u) << warnings;
}

TEST(Gltf, NonTrianglePrimitivesAreSkippedWithOneWarning) {
    const fs::path lines =
        sample("glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_01.gltf");
    std::string warnings;
    EXPECT_THROW(loadCapturing(lines, warnings), Error);
    EXPECT_EQ(occurrences(warnings, "primitive mode 1 (LINES) is not supported"), 1u) << warnings;
    EXPECT_THAT(loadError(lines), HasSubstr("no triangles: 1 primitive skipped"));
    World tris =
        loadGltf(sample("glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_06.gltf"));
    EXPECT_EQ(tris.triangleCount(), 2u);
}

TEST(Gltf, BrokenSampleFilesGiveClearErrors) {
    const fs::path recursive = sample("RecursiveNodes/RecursiveNodes.gltf");
    EXPECT_THAT(loadError(recursive), StartsWith(recursive.string() + ": "));
    EXPECT_THAT(loadError(recursive), HasSubstr("appears twice"));
    const fs::path inf = sample("BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb");
    EXPECT_THAT(loadError(inf), HasSubstr("is not finite"));
    EXPECT_THAT(loadError(sample("IndexOutOfRange/IndexOutOfRange.gltf")),
                HasSubstr("beyond vertex count"));
    EXPECT_THAT(loadError(sample("MissingBin/BoxTextured.gltf")),
                HasSubstr("File not found : BoxTextured0.bin"));
    EXPECT_THAT(loadError(sample("TestNoRootNode/NoScene.gltf")), HasSubstr("no triangles"));
    // The Draco-compressed sample loads now (test_gltf_draco.cpp).
    EXPECT_EQ(loadError(sample("draco/2CylinderEngine.gltf")), "");
}

// ---- our own files --------------------------------------------------------------------------

TEST(Gltf, AxisConversionIsAFixedRotation) {
    // axis.gltf: one triangle (1,2,3) (4,2,3) (1,5,3) facing glTF +Z, without normals.
    World w = loadGltf(gltfData("axis.gltf"));
    ASSERT_EQ(w.meshes.size(), 1u);
    const Mesh& mesh = w.meshes[0];
    ASSERT_EQ(mesh.indices.size(), 3u);
    // (x, y, z)_gltf -> (x, -z, y)_meridian.
    expectNear(mesh.positions[mesh.indices[0]], vec3(1, -3, 2));
    expectNear(mesh.positions[mesh.indices[1]], vec3(4, -3, 2));
    expectNear(mesh.positions[mesh.indices[2]], vec3(1, -3, 5));
    // Flat normal: glTF +Z (toward the viewer) is Meridian -Y (south); glTF up is Meridian up.
    for (const vec3& n : mesh.normals) expectNear(n, vec3(0, -1, 0));
    expectNear(vec3(w.instances[0].transform * vec4(1, 2, 3, 1)), vec3(1, 2, 3));
}

TEST(Gltf, NodeHierarchyAndPunctualLights) {
    // lights.gltf: root translated (10,0,0) (glTF) with a quad (matrix: scale 2, +1 in y), a point
    // light at (0,5,0) and a spot at (0,4,-2) rotated -90 degrees about X (pointing down).
    World w = loadGltf(gltfData("lights.gltf"));
    EXPECT_EQ(w.triangleCount(), 2u);
    ASSERT_EQ(w.instances.size(), 1u);
    ASSERT_EQ(w.materials.size(), 1u);
    EXPECT_NEAR(w.materials[0].baseColor.x, 0.5f, 1e-6f);
    EXPECT_NEAR(w.materials[0].roughness, 0.7f, 1e-6f);
    // The quad spans glTF [0,1]^2 x {0}: world glTF x in [10,12], y in [1,3], z = 0, which is
    // Meridian x in [10,12], y = 0, z in [1,3].
    const Aabb box = w.bounds();
    expectNear(box.min, vec3(10, 0, 1));
    expectNear(box.max, vec3(12, 0, 3));

    ASSERT_EQ(w.lights.size(), 2u);
    const Light& point = w.lights[0];
    EXPECT_EQ(point.type, Light::Type::Point);
    expectNear(point.position, vec3(10, 0, 5));
    expectNear(point.color, vec3(1.0f, 0.5f, 0.25f));
    EXPECT_FLOAT_EQ(point.intensity, 20.0f);
    EXPECT_FLOAT_EQ(point.range, 15.0f);
    EXPECT_FALSE(point.nightOnly);
    const Light& spot = w.lights[1];
    EXPECT_EQ(spot.type, Light::Type::Spot);
    expectNear(spot.position, vec3(10, 2, 4)); // glTF (10, 4, -2)
    expectNear(spot.direction, vec3(0, 0, -1));
    EXPECT_FLOAT_EQ(spot.innerConeAngle, 0.2f);
    EXPECT_FLOAT_EQ(spot.outerConeAngle, 0.6f);
    EXPECT_FALSE(spot.nightOnly);
}

TEST(Gltf, SmallGlbAndEmbeddedGltfLoad) {
    World glb = loadGltf(gltfData("small.glb"));
    World gltf = loadGltf(gltfData("quad.gltf"));
    EXPECT_EQ(glb.triangleCount(), 2u);
    EXPECT_EQ(gltf.triangleCount(), 2u);
    EXPECT_EQ(glb.meshes[0].positions, gltf.meshes[0].positions);
    EXPECT_EQ(glb.meshes[0].indices, gltf.meshes[0].indices);
}

TEST(Gltf, MaterialTexturesFromABufferView) {
    // textured.gltf: one 2x2 PNG (red, green / blue, half-transparent white) in a bufferView,
    // used as base colour and emissive (sRGB) and as normal and metallic-roughness (linear).
    World w = loadGltf(gltfData("textured.gltf"));
    ASSERT_EQ(w.materials.size(), 1u);
    const Material& m = w.materials[0];
    ASSERT_EQ(w.textures.size(), 2u); // one sRGB and one linear copy of the image
    EXPECT_EQ(m.baseColorTexture, m.emissiveTexture);
    EXPECT_EQ(m.normalTexture, m.metallicRoughnessTexture);
    EXPECT_NE(m.baseColorTexture, m.normalTexture);
    EXPECT_TRUE(w.textures[m.baseColorTexture].srgb);
    EXPECT_FALSE(w.textures[m.normalTexture].srgb);
    EXPECT_FLOAT_EQ(m.normalScale, 0.5f);
    EXPECT_FLOAT_EQ(m.emissiveStrength, 3.0f);
    expectNear(m.emissive, vec3(1.0f, 0.5f, 0.0f));
    EXPECT_TRUE(m.doubleSided);
    // glTF defaults: baseColorFactor 1, metallic 1, roughness 1.
    EXPECT_FLOAT_EQ(m.metallic, 1.0f);
    EXPECT_FLOAT_EQ(m.roughness, 1.0f);
    const Texture& tex = w.textures[m.baseColorTexture];
    ASSERT_EQ(tex.width, 2u);
    ASSERT_EQ(tex.height, 2u);
    const std::vector<uint8_t> expected = {255, 0, 0,   255, 0,   255, 0,   255,
                                           0,   0, 255, 255, 255, 255, 255, 128};
    EXPECT_EQ(tex.rgba, expected);
    // The file's normals (glTF +Z) and UVs are kept; tangents follow the UVs' +u (glTF +X).
    const Mesh& mesh = w.meshes[0];
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        expectNear(mesh.normals[i], vec3(0, -1, 0));
        expectNear(vec3(mesh.tangents[i]), vec3(1, 0, 0));
    }
    EXPECT_EQ(mesh.uvs[2], vec2(1, 1));
}

TEST(Gltf, TexturesAreSharedPerImageNotPerTextureEntry) {
    // textured.gltf with 12 more texture entries over its one image (other samplers too), each
    // used by one more material: still one sRGB and one linear texture.
    nlohmann::json j = nlohmann::json::parse(readTextFile(gltfData("textured.gltf")));
    j["samplers"] = {{{"wrapS", 33071}}, {{"magFilter", 9728}}};
    for (int e = 0; e < 12; ++e) {
        j["textures"].push_back({{"source", 0}, {"sampler", e % 2}});
        j["materials"].push_back(
            {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", e + 1}}}}},
             {"normalTexture", {{"index", 12 - e}}}});
    }
    const std::string text = j.dump();
    const World w = loadGltfFromMemory(
        std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()),
        "entries.gltf");
    ASSERT_EQ(w.materials.size(), 13u);
    ASSERT_EQ(w.textures.size(), 2u);
    for (const Material& m : w.materials) {
        EXPECT_EQ(m.baseColorTexture, w.materials[0].baseColorTexture);
        EXPECT_EQ(m.normalTexture, w.materials[0].normalTexture);
    }
    EXPECT_TRUE(w.textures[size_t(w.materials[0].baseColorTexture)].srgb);
    EXPECT_FALSE(w.textures[size_t(w.materials[0].normalTexture)].srgb);
    EXPECT_EQ(w.textures[0].rgba, w.textures[1].rgba); // the same pixels in both colour spaces
}

TEST(Gltf, TextureTransformIsBakedIntoTheUvs) {
    // textured.gltf with KHR_texture_transform on its base colour texture: uv' = T R S uv
    // (KHR_texture_transform README), checked against the untransformed file's UVs.
    const World plain = loadGltf(gltfData("textured.gltf"));
    nlohmann::json j = nlohmann::json::parse(readTextFile(gltfData("textured.gltf")));
    const float r = 0.3f;
    const vec2 offset(-0.2f, 0.1f), scale(1.5f, 0.5f);
    j["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] = {
        {"KHR_texture_transform",
         {{"offset", {offset.x, offset.y}}, {"rotation", r}, {"scale", {scale.x, scale.y}}}}};
    j["extensionsUsed"].push_back("KHR_texture_transform");
    const std::string text = j.dump();
    std::string warnings;
    testing::internal::CaptureStderr();
    const World moved = loadGltfFromMemory(
        std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()),
        "transform.gltf");
    warnings = testing::internal::GetCapturedStderr();
    // The other textures of the material have no transform: one warning that the base colour's
    // is used for all of them.
    EXPECT_EQ(occurrences(warnings, "KHR_texture_transform differs"), 1u) << warnings;
    ASSERT_EQ(moved.meshes.size(), plain.meshes.size());
    const Mesh& a = plain.meshes[0];
    const Mesh& b = moved.meshes[0];
    ASSERT_EQ(a.uvs.size(), b.uvs.size());
    for (size_t i = 0; i < a.uvs.size(); ++i) {
        const vec2 s = a.uvs[i] * scale;
        const vec2 rotated(std::cos(r) * s.x - std::sin(r) * s.y,
                           std::sin(r) * s.x + std::cos(r) * s.y);
        EXPECT_NEAR(b.uvs[i].x, rotated.x + offset.x, 1e-5f) << i;
        EXPECT_NEAR(b.uvs[i].y, rotated.y + offset.y, 1e-5f) << i;
    }
}

TEST(Gltf, MeshQuantizationLoads) {
    // KHR_mesh_quantization (required): int16 positions dequantized by the node's scale, int8
    // normalized normals and uint16 normalized texture coordinates, for one quad.
    std::vector<uint8_t> bin;
    auto put16 = [&](int v) {
        bin.push_back(uint8_t(v & 0xff));
        bin.push_back(uint8_t((v >> 8) & 0xff));
    };
    const int pos[4][3] = {{0, 0, 0}, {1000, 0, 0}, {1000, 0, -1000}, {0, 0, -1000}};
    for (const auto& p : pos) {
        for (int c = 0; c < 3; ++c) put16(p[c]);
        put16(0); // 4-byte alignment of each element (glTF 2.0, 3.6.2.4)
    }
    const size_t normalsAt = bin.size();
    for (int i = 0; i < 4; ++i) {
        for (int8_t c : {int8_t(0), int8_t(127), int8_t(0), int8_t(0)}) bin.push_back(uint8_t(c));
    }
    const size_t uvsAt = bin.size();
    const int uv[4][2] = {{0, 0}, {65535, 0}, {65535, 65535}, {0, 65535}};
    for (const auto& t : uv)
        for (int c = 0; c < 2; ++c) put16(t[c]);
    const size_t indicesAt = bin.size();
    for (int i : {0, 1, 2, 0, 2, 3}) put16(i);
    std::string b64;
    {
        static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        for (size_t i = 0; i < bin.size(); i += 3) {
            uint32_t v = uint32_t(bin[i]) << 16;
            if (i + 1 < bin.size()) v |= uint32_t(bin[i + 1]) << 8;
            if (i + 2 < bin.size()) v |= bin[i + 2];
            b64 += k[(v >> 18) & 63];
            b64 += k[(v >> 12) & 63];
            b64 += i + 1 < bin.size() ? k[(v >> 6) & 63] : '=';
            b64 += i + 2 < bin.size() ? k[v & 63] : '=';
        }
    }
    nlohmann::json j = {
        {"asset", {{"version", "2.0"}}},
        {"extensionsUsed", {"KHR_mesh_quantization"}},
        {"extensionsRequired", {"KHR_mesh_quantization"}},
        {"buffers",
         {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + b64}}}},
        {"bufferViews",
         {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", normalsAt}, {"byteStride", 8}},
          {{"buffer", 0},
           {"byteOffset", normalsAt},
           {"byteLength", uvsAt - normalsAt},
           {"byteStride", 4}},
          {{"buffer", 0}, {"byteOffset", uvsAt}, {"byteLength", indicesAt - uvsAt}},
          {{"buffer", 0}, {"byteOffset", indicesAt}, {"byteLength", bin.size() - indicesAt}}}},
        {"accessors",
         {{{"bufferView", 0},
           {"componentType", 5122},
           {"count", 4},
           {"type", "VEC3"},
           {"min", {0, 0, -1000}},
           {"max", {1000, 0, 0}}},
          {{"bufferView", 1},
           {"componentType", 5120},
           {"normalized", true},
           {"count", 4},
           {"type", "VEC3"}},
          {{"bufferView", 2},
           {"componentType", 5123},
           {"normalized", true},
           {"count", 4},
           {"type", "VEC2"}},
          {{"bufferView", 3}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}}}},
        {"meshes",
         {{{"primitives",
            {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}}},
              {"indices", 3}}}}}}},
        {"nodes", {{{"mesh", 0}, {"scale", {0.01, 0.01, 0.01}}}}},
        {"scenes", {{{"nodes", {0}}}}}};
    const std::string text = j.dump();
    std::string warnings;
    testing::internal::CaptureStderr();
    const World w = loadGltfFromMemory(
        std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()),
        "quantized.gltf");
    warnings = testing::internal::GetCapturedStderr();
    EXPECT_EQ(warnings.find("KHR_mesh_quantization"), std::string::npos) << warnings;
    ASSERT_EQ(w.triangleCount(), 2u);
    // 1000 units times the node's 0.01: a 10 m quad, glTF (x, 0, -z) is Meridian (x, z, 0).
    const Aabb box = w.bounds();
    expectNear(box.min, vec3(0, 0, 0), 1e-4f);
    expectNear(box.max, vec3(10, 10, 0), 1e-4f);
    expectNear(w.meshes[0].normals[0], vec3(0, 0, 1), 1e-5f);
    EXPECT_NEAR(w.meshes[0].uvs[2].x, 1.0f, 1e-6f);
    EXPECT_NEAR(w.meshes[0].uvs[2].y, 1.0f, 1e-6f);
}

TEST(Gltf, SparseAccessorsAndStridedViews) {
    // sparse.gltf: interleaved positions (stride 16), u8 indices, and a sparse substitution that
    // moves vertex 2 to (1, 1, 5) in glTF axes.
    World w = loadGltf(gltfData("sparse.gltf"));
    ASSERT_EQ(w.meshes.size(), 1u);
    EXPECT_EQ(w.triangleCount(), 2u);
    // Without normals the loader unwelds the quad into 6 flat-shaded corners.
    ASSERT_EQ(w.meshes[0].positions.size(), 6u);
    const Aabb box = w.bounds();
    expectNear(box.min, vec3(0, -5, 0));
    expectNear(box.max, vec3(1, 0, 1));
}

struct BrokenCase {
    const char* file;
    const char* message; // what the error must say, after "PATH: "
};

TEST(Gltf, EveryBrokenFileGivesItsOwnError) {
    const BrokenCase cases[] = {
        {"truncated.glb", "truncated GLB: the header says 776 bytes, the file has 517"},
        {"truncated.gltf", "parse error"},
        {"broken_json.gltf", "parse error"},
        {"accessor_out_of_range.gltf",
         "mesh 0 primitive 0 POSITION: accessor 0: 10 elements of 12 bytes (stride 12) from "
         "offset 0 run past the end of bufferView 0 (48 bytes)"},
        {"bufferview_out_of_range.gltf",
         "bufferView 0 (offset 0, length 400) runs past the end of buffer 0 (60 bytes)"},
        {"bad_index.gltf", "mesh 0 primitive 0: index 17 beyond vertex count 4"},
        {"missing_bin.gltf", "File not found : missing.bin"},
        {"missing_image.gltf", "image 0: cannot load 'missing.png'"},
        {"nan_position.gltf", "mesh 0 primitive 0: POSITION of vertex 2 is not finite"},
        {"degenerate.gltf", "mesh 0: all 2 triangles are degenerate (zero area)"},
        {"no_meshes.gltf", "no triangles: the scene has no meshes"},
        {"bad_magic.glb", "bad GLB magic"},
        {"bad_length.glb", "bad GLB length 8"},
    };
    for (const BrokenCase& c : cases) {
        const fs::path path = gltfData(c.file);
        ASSERT_TRUE(fs::exists(path)) << path;
        const std::string message = loadError(path);
        EXPECT_THAT(message, StartsWith(path.string() + ": ")) << c.file;
        EXPECT_THAT(message, HasSubstr(c.message)) << c.file;
        EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
    }
}

TEST(Gltf, DegenerateTrianglesAmongGoodOnesAreDroppedWithOneWarning) {
    // some_degenerate.gltf: the quad's 2 triangles plus 2 with repeated indices.
    std::string warnings;
    World w = loadCapturing(gltfData("some_degenerate.gltf"), warnings);
    EXPECT_EQ(w.triangleCount(), 2u);
    EXPECT_EQ(occurrences(warnings, "dropped 2 degenerate (zero-area) triangles"), 1u) << warnings;
}

TEST(Gltf, MemoryLoaderRefusesExternalUris) {
    const std::vector<uint8_t> quad = readFile(gltfData("quad.gltf"));
    World w = loadGltfFromMemory(quad, "quad-in-memory");
    EXPECT_EQ(w.triangleCount(), 2u);
    const std::vector<uint8_t> glb = readFile(gltfData("small.glb"));
    EXPECT_EQ(loadGltfFromMemory(glb, "glb-in-memory").triangleCount(), 2u);

    const std::vector<uint8_t> external = readFile(sample("BoxTextured-glTF/BoxTextured.gltf"));
    try {
        loadGltfFromMemory(external, "box-in-memory");
        FAIL() << "external buffer loaded from memory";
    } catch (const Error& e) {
        EXPECT_THAT(e.what(), StartsWith("box-in-memory: "));
        EXPECT_THAT(e.what(), HasSubstr("external URIs are refused when loading from memory"));
    }
}

TEST(Gltf, EveryTruncationAndRandomCorruptionIsAnErrorNotACrash) {
    for (const char* file :
         {"small.glb", "quad.gltf", "lights.gltf", "textured.gltf", "sparse.gltf"}) {
        const std::vector<uint8_t> bytes = readFile(gltfData(file));
        size_t end = bytes.size(); // cutting trailing white space off JSON leaves it valid
        while (end > 0 && std::isspace(bytes[end - 1])) --end;
        for (size_t n = 0; n < end; ++n) {
            std::span<const uint8_t> prefix(bytes.data(), n);
            EXPECT_THROW(loadGltfFromMemory(prefix, file), Error) << file << " cut at " << n;
        }
        std::mt19937 rng(1234);
        for (int trial = 0; trial < 300; ++trial) {
            std::vector<uint8_t> copy = bytes;
            for (int k = 0; k < 4; ++k) copy[rng() % copy.size()] = uint8_t(rng());
            try {
                World w = loadGltfFromMemory(copy, file);
                EXPECT_GT(w.triangleCount(), 0u);
            } catch (const Error&) {
                // The expected outcome for most corruptions.
            }
        }
    }
}

// ---- saving ---------------------------------------------------------------------------------

World handMadeWorld() {
    World w;
    Texture tex;
    tex.name = "checker";
    tex.width = 4;
    tex.height = 2;
    for (uint32_t i = 0; i < tex.width * tex.height; ++i)
        for (uint8_t c :
             {uint8_t(i * 30), uint8_t(255 - i * 20), uint8_t(i % 2 ? 255 : 0), uint8_t(255)})
            tex.rgba.push_back(c);
    w.textures.push_back(tex);

    Material stone;
    stone.name = "stone";
    stone.baseColor = vec4(0.6f, 0.5f, 0.4f, 1.0f);
    stone.baseColorTexture = 0;
    stone.roughness = 0.9f;
    stone.metallic = 0.0f;
    Material glow;
    glow.name = "glow";
    glow.emissive = vec3(4.0f, 2.0f, 1.0f); // above 1: saved through emissive_strength
    glow.doubleSided = true;
    w.materials = {stone, glow};

    // A ground quad in the XY plane (Z up) and a unit cube-ish wedge.
    Mesh ground;
    ground.name = "ground";
    ground.positions = {{-10, -10, 0}, {10, -10, 0}, {10, 10, 0}, {-10, 10, 0}};
    ground.normals.assign(4, vec3(0, 0, 1));
    ground.tangents.assign(4, vec4(1, 0, 0, 1));
    ground.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    ground.indices = {0, 1, 2, 0, 2, 3};
    ground.material = 0;
    Mesh wedge;
    wedge.name = "wedge";
    wedge.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 2}};
    wedge.normals = {{0, 0, -1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    wedge.indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    wedge.material = 1;
    w.meshes = {ground, wedge};

    w.instances.push_back({0, mat4(1.0f)});
    mat4 t = glm::translate(mat4(1.0f), vec3(3, 4, 5));
    t = glm::rotate(t, 0.7f, vec3(0, 0, 1));
    t = glm::scale(t, vec3(2, 2, 3));
    w.instances.push_back({1, t});
    w.instances.push_back({1, glm::translate(mat4(1.0f), vec3(-5, 2, 0))});

    Light lamp;
    lamp.type = Light::Type::Point;
    lamp.position = vec3(1, 2, 3);
    lamp.color = vec3(1.0f, 0.8f, 0.6f);
    lamp.intensity = 40.0f;
    lamp.range = 12.0f;
    Light spot;
    spot.type = Light::Type::Spot;
    spot.position = vec3(-4, 0, 6);
    spot.direction = glm::normalize(vec3(0.3f, -0.2f, -1.0f));
    spot.innerConeAngle = 0.3f;
    spot.outerConeAngle = 0.5f;
    w.lights = {lamp, spot};
    return w;
}

void expectSameWorld(const World& a, const World& b) {
    EXPECT_EQ(b.triangleCount(), a.triangleCount());
    EXPECT_EQ(b.instances.size(), a.instances.size());
    EXPECT_EQ(b.materials.size(), a.materials.size());
    EXPECT_EQ(b.textures.size(), a.textures.size());
    expectNear(b.bounds().min, a.bounds().min, 1e-4f);
    expectNear(b.bounds().max, a.bounds().max, 1e-4f);
    ASSERT_EQ(b.lights.size(), a.lights.size());
    for (size_t i = 0; i < a.lights.size(); ++i) {
        EXPECT_EQ(b.lights[i].type, a.lights[i].type);
        expectNear(b.lights[i].position, a.lights[i].position, 1e-4f);
        expectNear(b.lights[i].color, a.lights[i].color);
        EXPECT_NEAR(b.lights[i].intensity, a.lights[i].intensity, 1e-4f);
        EXPECT_NEAR(b.lights[i].range, a.lights[i].range, 1e-4f);
        if (a.lights[i].type == Light::Type::Spot) {
            expectNear(b.lights[i].direction, a.lights[i].direction, 1e-4f);
            EXPECT_NEAR(b.lights[i].innerConeAngle, a.lights[i].innerConeAngle, 1e-6f);
            EXPECT_NEAR(b.lights[i].outerConeAngle, a.lights[i].outerConeAngle, 1e-6f);
        }
    }
    // World-space geometry survives triangle by triangle.
    const FlatScene fa = flatten(a), fb = flatten(b);
    ASSERT_EQ(fa.indices.size(), fb.indices.size());
    for (size_t i = 0; i < fa.indices.size(); ++i) {
        expectNear(fb.positions[fb.indices[i]], fa.positions[fa.indices[i]], 1e-4f);
        expectNear(fb.normals[fb.indices[i]], fa.normals[fa.indices[i]], 1e-4f);
    }
}

TEST(Gltf, SaveLoadRoundTripGlbAndGltf) {
    const World world = handMadeWorld();
    const fs::path dir = test::testOutDir("gltf_round_trip");
    for (const char* name : {"world.glb", "world.gltf"}) {
        const fs::path path = dir / name;
        saveGltf(world, path);
        ASSERT_TRUE(fs::exists(path));
        const World back = loadGltf(path);
        SCOPED_TRACE(name);
        expectSameWorld(world, back);
        EXPECT_EQ(back.textures[0].rgba, world.textures[0].rgba);
        EXPECT_EQ(back.textures[0].width, 4u);
        EXPECT_NEAR(back.materials[0].baseColor.y, 0.5f, 1e-6f);
        EXPECT_NEAR(back.materials[0].roughness, 0.9f, 1e-6f);
        EXPECT_EQ(back.materials[0].baseColorTexture, 0);
        EXPECT_TRUE(back.materials[1].doubleSided);
        const vec3 emissive = back.materials[1].emissive * back.materials[1].emissiveStrength;
        expectNear(emissive, vec3(4, 2, 1), 1e-4f);
        // Saving again gives the same bytes (nothing depends on time or addresses).
        const fs::path again = dir / (std::string("again_") + name);
        saveGltf(world, again);
        EXPECT_EQ(readFile(again), readFile(path));
    }
    // The .glb is binary, the .gltf is JSON with an embedded base64 buffer.
    const std::vector<uint8_t> glb = readFile(dir / "world.glb");
    ASSERT_GE(glb.size(), 4u);
    EXPECT_EQ(std::string(glb.begin(), glb.begin() + 4), "glTF");
    EXPECT_THAT(readTextFile(dir / "world.gltf"),
                HasSubstr("data:application/octet-stream;base64,"));
}

TEST(Gltf, SaveRefusesOtherExtensionsAndLeavesNoFile) {
    const fs::path dir = test::testOutDir("gltf_bad_ext");
    EXPECT_THROW(saveGltf(handMadeWorld(), dir / "world.obj"), Error);
    World broken = handMadeWorld();
    broken.meshes[0].indices.push_back(99);
    broken.meshes[0].indices.push_back(0);
    broken.meshes[0].indices.push_back(1);
    try {
        saveGltf(broken, dir / "broken.glb");
        FAIL() << "saved a mesh with an index out of range";
    } catch (const Error& e) {
        EXPECT_THAT(e.what(), HasSubstr("mesh 0: index 99 beyond vertex count 4"));
    }
    EXPECT_TRUE(fs::is_empty(dir));
}

TEST(Gltf, SampleFilesSurviveASaveLoadRoundTrip) {
    const fs::path dir = test::testOutDir("gltf_sample_round_trip");
    for (const char* rel :
         {"BoxTextured-glTF/BoxTextured.gltf", "2CylinderEngine-glTF-Binary/2CylinderEngine.glb"}) {
        const World a = loadGltf(sample(rel));
        const fs::path out = dir / (fs::path(rel).stem().string() + ".glb");
        saveGltf(a, out);
        const World b = loadGltf(out);
        SCOPED_TRACE(rel);
        EXPECT_EQ(b.triangleCount(), a.triangleCount());
        expectNear(b.bounds().min, a.bounds().min, 1e-3f);
        expectNear(b.bounds().max, a.bounds().max, 1e-3f);
    }
}

} // namespace
} // namespace meridian

namespace meridian {
namespace {

TEST(Gltf, TownSurvivesASaveLoadRoundTrip) {
    // The generated town through .glb and back: same triangles (world space), bounds and lights,
    // except that glTF lights load as always on (nightOnly is a town concept glTF cannot carry).
    const World town = generateTown(TownParams{});
    const fs::path path = test::testOutDir("gltf_town") / "town.glb";
    saveGltf(town, path);
    const World back = loadGltf(path);
    expectSameWorld(town, back);
    for (const Light& l : back.lights) EXPECT_FALSE(l.nightOnly);
}

} // namespace
} // namespace meridian
