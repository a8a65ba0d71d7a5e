// Alpha-masked materials (glTF alphaMode MASK, shaders/shared/alpha.h) in the CPU's rays and the
// height field, and loaded from glTF: a plane whose texture has holes over a ground plane.
#include "core/error.h"
#include "core/file.h"
#include "scene/heightfield.h"
#include "scene/raytrace.h"
#include "scene/scene.h"
#include "support/cli.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace meridian {

using scene::buildHeightField;
using scene::hashWorld;
using scene::loadGltf;
using scene::RayHit;
using scene::RayScene;
using scene::saveGltf;

namespace {

void addQuad(World& w, vec3 a, vec3 b, vec3 c, vec3 d, uint32_t material) {
    Mesh m;
    m.positions = {a, b, c, d};
    const vec3 n = glm::normalize(glm::cross(b - a, c - a));
    m.normals.assign(4, n);
    m.tangents.assign(4, vec4(1, 0, 0, 1));
    m.uvs = {vec2(0, 0), vec2(1, 0), vec2(1, 1), vec2(0, 1)};
    m.indices = {0, 1, 2, 0, 2, 3};
    m.material = material;
    w.meshes.push_back(m);
    w.instances.push_back({uint32_t(w.meshes.size() - 1), mat4(1.0f)});
}

// Ground at z = 0 over [-10, 10]^2 and, at z = 3 over [-5, 5]^2, a plane whose 8 x 8 texture is
// transparent (alpha 0) in its west half (u < 0.5, so x < 0) and opaque in its east half.
World planeWithHoles(float cutoff = 0.5f, float factorAlpha = 1.0f) {
    World w;
    w.materials.push_back({});
    Material masked;
    masked.baseColor = vec4(0.8f, 0.8f, 0.8f, factorAlpha);
    masked.baseColorTexture = 0;
    masked.alphaCutoff = cutoff;
    masked.doubleSided = true;
    w.materials.push_back(masked);
    Texture t;
    t.width = t.height = 8;
    t.rgba.resize(8 * 8 * 4, 255);
    for (uint32_t y = 0; y < 8; ++y)
        for (uint32_t x = 0; x < 4; ++x) t.rgba[(y * 8 + x) * 4 + 3] = 0;
    w.textures.push_back(t);
    addQuad(w, vec3(-10, -10, 0), vec3(10, -10, 0), vec3(10, 10, 0), vec3(-10, 10, 0), 0);
    addQuad(w, vec3(-5, -5, 3), vec3(5, -5, 3), vec3(5, 5, 3), vec3(-5, 5, 3), 1);
    return w;
}

TEST(Alpha, TheSharedTestIsFactorTimesTextureAgainstTheCutoff) {
    const World w = planeWithHoles();
    EXPECT_FALSE(alphaCovers(w, 1, vec2(0.2f, 0.5f))); // a hole
    EXPECT_TRUE(alphaCovers(w, 1, vec2(0.8f, 0.5f)));
    EXPECT_TRUE(alphaCovers(w, 0, vec2(0.2f, 0.5f))); // opaque material
    // Factor 0.4 times an opaque texel is under the 0.5 cutoff; 0.6 is over it.
    EXPECT_FALSE(alphaCovers(planeWithHoles(0.5f, 0.4f), 1, vec2(0.8f, 0.5f)));
    EXPECT_TRUE(alphaCovers(planeWithHoles(0.5f, 0.6f), 1, vec2(0.8f, 0.5f)));
    // Cutoff 0 is opaque whatever the alpha.
    EXPECT_TRUE(alphaCovers(planeWithHoles(0.0f), 1, vec2(0.2f, 0.5f)));
}

TEST(Alpha, RaysPassThroughTheHolesOnly) {
    const World w = planeWithHoles();
    const FlatScene flat = flatten(w);
    const RayScene cut(flat, &w);
    const RayScene opaque(flat);
    EXPECT_TRUE(cut.hasAlphaMasks());
    EXPECT_FALSE(opaque.hasAlphaMasks());
    for (float y : {-3.7f, 0.3f, 4.1f}) {
        for (float x : {-4.5f, -2.5f, -0.6f, 0.6f, 2.5f, 4.5f}) {
            const bool hole = x < 0.0f;
            const RayHit h = cut.intersect(vec3(x, y, 10), vec3(0, 0, -1));
            ASSERT_TRUE(h.hit());
            EXPECT_NEAR(10.0f - h.t, hole ? 0.0f : 3.0f, 1e-4f) << x << ", " << y;
            EXPECT_NEAR(10.0f - opaque.intersect(vec3(x, y, 10), vec3(0, 0, -1)).t, 3.0f, 1e-4f);
            // Light from straight above reaches the ground through the holes only.
            EXPECT_EQ(cut.occluded(vec3(x, y, 0.01f), vec3(0, 0, 1)), !hole) << x << ", " << y;
            EXPECT_TRUE(opaque.occluded(vec3(x, y, 0.01f), vec3(0, 0, 1)));
        }
    }
    // Packets agree with single rays.
    vec3 o[16], d[16];
    RayHit hits[16];
    bool blocked[16];
    for (int i = 0; i < 16; ++i) {
        o[i] = vec3(-4.5f + 0.6f * float(i), 1.0f, 0.01f);
        d[i] = vec3(0, 0, 1);
    }
    cut.intersect16(16, o, d, 0.0f, 100.0f, hits);
    cut.occluded16(16, o, d, 0.0f, 100.0f, blocked);
    for (int i = 0; i < 16; ++i) {
        if (std::abs(o[i].x) < 0.2f) continue; // the bilinear edge between hole and plane
        EXPECT_EQ(hits[i].hit(), o[i].x > 0.0f) << o[i].x;
        EXPECT_EQ(blocked[i], o[i].x > 0.0f) << o[i].x;
    }
}

TEST(Alpha, HeightFieldSeesTheGroundThroughTheHoles) {
    const World w = planeWithHoles();
    const FlatScene flat = flatten(w);
    const RayScene rays(flat, &w);
    const HeightField f = buildHeightField(rays, vec2(-10), vec2(20), 0.5f);
    int holes = 0, solid = 0;
    for (int y = 0; y < int(f.height); ++y)
        for (int x = 0; x < int(f.width); ++x) {
            const vec2 c = f.texelCenter(x, y);
            if (std::abs(c.x) > 5 || std::abs(c.y) > 5 || std::abs(c.x) < 0.3f) continue;
            const bool hole = c.x < 0.0f;
            ASSERT_NEAR(f.at(x, y), hole ? 0.0f : 3.0f, 1e-4f) << c.x << ", " << c.y;
            (hole ? holes : solid)++;
        }
    EXPECT_GT(holes, 100);
    EXPECT_GT(solid, 100);
}

TEST(Alpha, GltfMaskAndBlendLoadAndRoundTrip) {
    const auto dir = test::testOutDir("alpha_gltf");
    const World w = planeWithHoles(0.3f);
    saveGltf(w, dir / "mask.gltf");
    const World back = loadGltf(dir / "mask.gltf");
    ASSERT_EQ(back.materials.size(), 2u);
    EXPECT_EQ(back.materials[0].alphaCutoff, 0.0f);
    EXPECT_FLOAT_EQ(back.materials[1].alphaCutoff, 0.3f);
    EXPECT_NE(hashWorld(back), hashWorld(planeWithHoles(0.0f)));
    // BLEND loads as MASK at 0.5, with one warning for the file.
    nlohmann::json j = nlohmann::json::parse(readTextFile(dir / "mask.gltf"));
    j["materials"][0]["alphaMode"] = "BLEND";
    j["materials"][1]["alphaMode"] = "BLEND";
    j["materials"][1].erase("alphaCutoff");
    writeFileAtomic(dir / "blend.gltf", j.dump());
    testing::internal::CaptureStderr(); // where logWarn writes
    const World blend = loadGltf(dir / "blend.gltf");
    const std::string warnings = testing::internal::GetCapturedStderr();
    EXPECT_FLOAT_EQ(blend.materials[0].alphaCutoff, 0.5f);
    EXPECT_FLOAT_EQ(blend.materials[1].alphaCutoff, 0.5f);
    size_t count = 0;
    for (size_t at = warnings.find("BLEND"); at != std::string::npos;
         at = warnings.find("BLEND", at + 1))
        ++count;
    EXPECT_EQ(count, 1u) << warnings;
    // An alphaMode that glTF does not define is an error naming the material.
    j["materials"][1]["alphaMode"] = "CUTOUT";
    writeFileAtomic(dir / "bad.gltf", j.dump());
    try {
        loadGltf(dir / "bad.gltf");
        ADD_FAILURE() << "alphaMode CUTOUT was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("CUTOUT"), std::string::npos) << e.what();
    }
}

} // namespace
} // namespace meridian
