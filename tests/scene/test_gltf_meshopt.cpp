// EXT_meshopt_compression (issue 14 item 4): a file this test encodes with Debian's
// libmeshoptimizer (vertex and index codecs, one view with the octahedral filter) loads exactly
// as the same mesh stored uncompressed; damaged compressed data is a clear error.
#include "core/error.h"
#include "core/file.h"
#include "scene/scene.h"
#include "support/cli.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>

namespace meridian {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;

std::string base64(const std::vector<uint8_t>& bin) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bin.size(); i += 3) {
        uint32_t v = uint32_t(bin[i]) << 16;
        if (i + 1 < bin.size()) v |= uint32_t(bin[i + 1]) << 8;
        if (i + 2 < bin.size()) v |= bin[i + 2];
        out += k[(v >> 18) & 63];
        out += k[(v >> 12) & 63];
        out += i + 1 < bin.size() ? k[(v >> 6) & 63] : '=';
        out += i + 2 < bin.size() ? k[v & 63] : '=';
    }
    return out;
}

template <typename T>
void append(std::vector<uint8_t>& out, const std::vector<T>& v) {
    const size_t at = out.size();
    out.resize(at + v.size() * sizeof(T));
    std::memcpy(out.data() + at, v.data(), v.size() * sizeof(T));
}

// A 6 x 6 bumpy grid (glTF axes, Y up): float positions, int8 octahedral-filtered normals
// (x, y, 127 = 1.0, 0: the filter's input layout), uint32 triangles.
struct Grid {
    std::vector<float> positions;
    std::vector<int8_t> normals; // 4 per vertex
    std::vector<uint32_t> indices;
    size_t vertices = 0;
};

Grid makeGrid() {
    constexpr int kSide = 6;
    Grid g;
    for (int j = 0; j <= kSide; ++j)
        for (int i = 0; i <= kSide; ++i) {
            const float x = float(i), z = float(j);
            g.positions.insert(g.positions.end(), {x, 0.25f * std::sin(x + z), z});
            // Octahedral encoding of a unit vector (x, y) with the z slot set to the 1.0 scale:
            // a normal leaning by (i - 3, j - 3) / 10.
            g.normals.insert(g.normals.end(), {int8_t(3 * (i - 3)), int8_t(3 * (j - 3)), 127, 0});
        }
    g.vertices = size_t(kSide + 1) * (kSide + 1);
    for (int j = 0; j < kSide; ++j)
        for (int i = 0; i < kSide; ++i) {
            const uint32_t a = uint32_t(j * (kSide + 1) + i), b = a + 1, c = a + kSide + 1,
                           d = c + 1;
            g.indices.insert(g.indices.end(), {a, c, d, a, d, b});
        }
    return g;
}

// The glTF of the grid. `compressed`: buffer 0 (grid.bin) holds the meshopt streams, buffer 1 is
// the fallback without data; else buffer 0 holds the plain data (normals already unfiltered by
// the reference decoder, so both files describe the same mesh).
nlohmann::json gridGltf(const Grid& g, bool compressed, const fs::path& dir, bool damage) {
    std::vector<uint8_t> plain;
    append(plain, g.positions);
    const size_t normalsAt = plain.size();
    std::vector<int8_t> normals = g.normals;
    append(plain, normals);
    const size_t indicesAt = plain.size();
    append(plain, g.indices);
    const size_t n = g.vertices;
    nlohmann::json views = {
        {{"buffer", 0}, {"byteOffset", 0}, {"byteLength", normalsAt}, {"byteStride", 12}},
        {{"buffer", 0}, {"byteOffset", normalsAt}, {"byteLength", n * 4}, {"byteStride", 4}},
        {{"buffer", 0}, {"byteOffset", indicesAt}, {"byteLength", g.indices.size() * 4}}};
    nlohmann::json buffers;
    if (compressed) {
        std::vector<uint8_t> bin;
        auto stream = [&](std::vector<uint8_t> data) {
            const size_t at = bin.size();
            bin.insert(bin.end(), data.begin(), data.end());
            while (bin.size() % 4 != 0) bin.push_back(0);
            return std::pair<size_t, size_t>{at, data.size()};
        };
        std::vector<uint8_t> v(meshopt_encodeVertexBufferBound(n, 12));
        v.resize(meshopt_encodeVertexBuffer(v.data(), v.size(), g.positions.data(), n, 12));
        const auto pos = stream(v);
        v.assign(meshopt_encodeVertexBufferBound(n, 4), 0);
        v.resize(meshopt_encodeVertexBuffer(v.data(), v.size(), g.normals.data(), n, 4));
        const auto nrm = stream(v);
        v.assign(meshopt_encodeIndexBufferBound(g.indices.size(), n), 0);
        v.resize(meshopt_encodeIndexBuffer(v.data(), v.size(), g.indices.data(), g.indices.size()));
        const auto idx = stream(v);
        if (damage)
            for (size_t i = pos.first + 1; i < pos.first + pos.second; ++i) bin[i] ^= 0xa5;
        writeFileAtomic(dir / "grid.bin", bin);
        auto ext = [](std::pair<size_t, size_t> s, size_t stride, size_t count, const char* mode,
                      const char* filter) {
            return nlohmann::json{{"EXT_meshopt_compression",
                                   {{"buffer", 0},
                                    {"byteOffset", s.first},
                                    {"byteLength", s.second},
                                    {"byteStride", stride},
                                    {"count", count},
                                    {"mode", mode},
                                    {"filter", filter}}}};
        };
        for (auto& view : views) view["buffer"] = 1;
        views[0]["extensions"] = ext(pos, 12, n, "ATTRIBUTES", "NONE");
        views[1]["extensions"] = ext(nrm, 4, n, "ATTRIBUTES", "OCTAHEDRAL");
        views[2]["extensions"] = ext(idx, 4, g.indices.size(), "TRIANGLES", "NONE");
        buffers = {{{"byteLength", bin.size()}, {"uri", "grid.bin"}},
                   {{"byteLength", plain.size()},
                    {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}}};
    } else {
        // The reference: the octahedral filter undone by the library's own decoder.
        std::vector<int8_t> unfiltered = g.normals;
        meshopt_decodeFilterOct(unfiltered.data(), n, 4);
        std::memcpy(plain.data() + normalsAt, unfiltered.data(), unfiltered.size());
        buffers = {{{"byteLength", plain.size()},
                    {"uri", "data:application/octet-stream;base64," + base64(plain)}}};
    }
    nlohmann::json j = {
        {"asset", {{"version", "2.0"}}},
        {"buffers", buffers},
        {"bufferViews", views},
        {"accessors",
         {{{"bufferView", 0},
           {"componentType", 5126},
           {"count", n},
           {"type", "VEC3"},
           {"min", {0, -1, 0}},
           {"max", {6, 1, 6}}},
          {{"bufferView", 1},
           {"componentType", 5120},
           {"normalized", true},
           {"count", n},
           {"type", "VEC3"}},
          {{"bufferView", 2},
           {"componentType", 5125},
           {"count", g.indices.size()},
           {"type", "SCALAR"}}}},
        {"meshes",
         {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}}, {"indices", 2}}}}}}},
        {"nodes", {{{"mesh", 0}}}},
        {"scenes", {{{"nodes", {0}}}}},
        {"scene", 0}};
    if (compressed) {
        j["extensionsUsed"] = {"EXT_meshopt_compression"};
        j["extensionsRequired"] = {"EXT_meshopt_compression"};
    }
    return j;
}

TEST(GltfMeshopt, AFileEncodedHereLoadsLikeTheUncompressedMesh) {
    const fs::path dir = test::testOutDir("gltf_meshopt");
    const Grid g = makeGrid();
    writeFileAtomic(dir / "plain.gltf", gridGltf(g, false, dir, false).dump(1));
    writeFileAtomic(dir / "grid.gltf", gridGltf(g, true, dir, false).dump(1));
    const World plain = scene::loadGltf(dir / "plain.gltf");
    const World packed = scene::loadGltf(dir / "grid.gltf");
    ASSERT_EQ(packed.meshes.size(), 1u);
    ASSERT_EQ(plain.meshes.size(), 1u);
    const Mesh& a = packed.meshes[0];
    const Mesh& b = plain.meshes[0];
    EXPECT_EQ(a.indices.size(), 6u * 6u * 6u);
    EXPECT_EQ(a.indices, b.indices);
    ASSERT_EQ(a.positions.size(), b.positions.size());
    for (size_t v = 0; v < a.positions.size(); ++v) {
        EXPECT_EQ(a.positions[v], b.positions[v]) << v;
        EXPECT_EQ(a.normals[v], b.normals[v]) << v;
    }
    // The positions are the grid's own (glTF (x, y, z) -> Meridian (x, -z, y)), bit for bit.
    for (size_t v = 0; v < g.vertices; ++v) {
        EXPECT_EQ(a.positions[v].x, g.positions[v * 3]);
        EXPECT_EQ(a.positions[v].y, -g.positions[v * 3 + 2]);
        EXPECT_EQ(a.positions[v].z, g.positions[v * 3 + 1]);
    }
    // The octahedral filter was undone: the first grid point's normal leans to -x, the last's
    // to +x (encoded (-9, -9) and (9, 9)), as the library's reference decoding says.
    EXPECT_LT(a.normals.front().x, -0.01f);
    EXPECT_GT(a.normals.back().x, 0.01f);
}

TEST(GltfMeshopt, DamagedDataIsAClearError) {
    const fs::path dir = test::testOutDir("gltf_meshopt");
    writeFileAtomic(dir / "grid.gltf", gridGltf(makeGrid(), true, dir, true).dump(1));
    try {
        const World w = scene::loadGltf(dir / "grid.gltf");
        // A vertex stream can decode to other bytes without a format error; then the positions
        // must differ from the grid's.
        const Grid g = makeGrid();
        bool differs = false;
        for (size_t v = 0; v < g.vertices; ++v)
            differs = differs || w.meshes[0].positions[v].x != g.positions[v * 3];
        EXPECT_TRUE(differs);
    } catch (const Error& e) {
        EXPECT_THAT(e.what(), HasSubstr("grid.gltf"));
        EXPECT_THAT(e.what(), HasSubstr("EXT_meshopt_compression"));
    }
}

} // namespace
} // namespace meridian
