// SSR on the GPU (validation on, zero messages), driven by the renderer's G-buffer pass: a mirror
// plane under a box. The reflected box appears where geometry says it must (the analytic
// reflected ray hits the box face at H; the march's hit lies at H's projection, read back), with
// the box's radiance; rays that leave the screen take the sky cube occluded by world AO; tiles
// without reflective pixels are not marched; rain wetness makes a rough street reflect.
#include "core/colour.h"
#include "render/ssr_pass.h"
#include "shaders/shared/sky.h"

#include "gfx/testing.h"
#include "pass_harness.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

using namespace meridian;
using namespace meridian::render;

namespace {

class Ssr : public gfx::testing::GpuTest {};

const vec3 kBoxLo(-1.5f, 0.0f, 0.6f), kBoxHi(1.5f, 1.5f, 2.4f);
const vec3 kRed(0.8f, 0.1f, 0.1f);
constexpr float kWorldAo = 0.8f;

World mirrorAndBox(float planeRoughness) {
    World w;
    Material plane = test::greyMaterial(0.2f, "mirror");
    plane.roughness = planeRoughness;
    Material box = test::greyMaterial(1.0f, "box");
    box.baseColor = vec4(kRed, 1.0f);
    box.roughness = 0.9f;
    w.materials = {plane, box};
    w.meshes = {test::planeMesh(200.0f, 0), test::boxMesh(kBoxLo, kBoxHi, 1)};
    w.instances = {{0, mat4(1.0f)}, {1, mat4(1.0f)}};
    return w;
}

Camera mirrorCamera() {
    Camera cam;
    cam.position = vec3(0.3f, -7.0f, 2.2f);
    cam.target = vec3(0.0f, 1.0f, 0.7f);
    return cam;
}

std::array<vec3, 6> skyCube() {
    return {vec3(0.2f, 0.3f, 0.4f), vec3(0.25f, 0.3f, 0.35f), vec3(0.5f, 0.6f, 0.9f),
            vec3(0.3f, 0.3f, 0.4f), vec3(1.0f, 1.2f, 1.6f),   vec3(0.05f)};
}

// Slab test against the box (grown by `margin` on every side): the entry distance along
// o + d t, and the axis of the entry face.
std::optional<std::pair<float, int>> hitBox(vec3 o, vec3 d, float margin = 0.0f) {
    const vec3 kBoxLo = ::kBoxLo - vec3(margin), kBoxHi = ::kBoxHi + vec3(margin);
    float t0 = 0.0f, t1 = 1e30f;
    int axis = -1;
    for (int a = 0; a < 3; ++a) {
        if (std::abs(d[a]) < 1e-12f) {
            if (o[a] < kBoxLo[a] || o[a] > kBoxHi[a]) return std::nullopt;
            continue;
        }
        float n = (kBoxLo[a] - o[a]) / d[a], f = (kBoxHi[a] - o[a]) / d[a];
        if (n > f) std::swap(n, f);
        if (n > t0) {
            t0 = n;
            axis = a;
        }
        t1 = std::min(t1, f);
        if (t0 > t1) return std::nullopt;
    }
    if (axis < 0) return std::nullopt;
    return std::make_pair(t0, axis);
}

gfx::Image uploadLayer(gfx::Context& ctx, uint32_t w, uint32_t h, const std::vector<float>& rgba,
                       const char* name) {
    gfx::Image img = gfx::createImage(
        ctx, {.format = VK_FORMAT_R16G16B16A16_SFLOAT, .width = w, .height = h, .name = name});
    const std::vector<uint8_t> bytes = gfx::encodeTexels(img.format, rgba);
    gfx::uploadImage(ctx, img, bytes.data(), bytes.size(),
                     VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    return img;
}

struct SsrRun {
    ImageF position, normal, hit, ssr;
    uint32_t tiles = 0;
};

// G-buffer of `world`, lighting layers made by hand (direct = the albedo, so the reflected
// radiance of a surface is its albedo; sky = 0 with world AO kWorldAo; indirect = 0), one SSR
// frame.
SsrRun runSsr(gfx::Context& ctx, const World& world, const Camera& cam, VkExtent2D e,
              float wetness) {
    test::GBufferHarness g(ctx, world);
    g.prepare(e);
    gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) { g.record(cmd, cam, wetness); });
    SsrRun run;
    run.position = g.read(g.gbuffer.position);
    run.normal = g.read(g.gbuffer.normal);
    std::vector<float> albedo = gfx::readImageFloat(ctx, g.gbuffer.albedo);
    // The albedo target is sRGB-encoded and the read-back returns the stored (encoded) values:
    // decode them, as FrameRenderer::readLayer does, so that direct = the linear albedo.
    for (size_t i = 0; i < albedo.size(); ++i)
        albedo[i] = i % 4 == 3 ? 1.0f : srgbToLinear(albedo[i]);
    std::vector<float> sky(albedo.size(), 0.0f), zero(albedo.size(), 0.0f);
    for (size_t i = 3; i < sky.size(); i += 4) sky[i] = kWorldAo;
    gfx::Image direct = uploadLayer(ctx, e.width, e.height, albedo, "test direct");
    gfx::Image skyImg = uploadLayer(ctx, e.width, e.height, sky, "test sky");
    gfx::Image indirect = uploadLayer(ctx, e.width, e.height, zero, "test indirect");
    SsrPass ssr = createSsrPass(ctx);
    resize(ctx, ssr, e);
    const SsrView view{test::GBufferHarness::viewProj(cam, e), cam.position, skyCube()};
    gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) {
        record(cmd, ssr, g.gbuffer, SsrInputs{&direct, &skyImg, &indirect}, view);
    });
    run.hit = g.read(ssr.hit);
    run.ssr = g.read(ssr.ssr);
    run.tiles = readListedTiles(ctx, ssr);
    destroy(ctx, ssr);
    gfx::destroyImage(ctx, direct);
    gfx::destroyImage(ctx, skyImg);
    gfx::destroyImage(ctx, indirect);
    return run;
}

} // namespace

TEST_F(Ssr, MirrorPlaneReflectsTheBoxWhereGeometrySaysAndTheSkyElsewhere) {
    const Camera cam = mirrorCamera();
    const VkExtent2D e{128, 96};
    const SsrRun run = runSsr(ctx(), mirrorAndBox(0.0f), cam, e, 0.0f);
    const mat4 vp = test::GBufferHarness::viewProj(cam, e);
    const SsrSettings settings;
    const auto sky = skyCube();
    int boxChecked = 0, skyChecked = 0;
    for (uint32_t hy = 1; hy + 1 < run.hit.height; ++hy)
        for (uint32_t hx = 1; hx + 1 < run.hit.width; ++hx) {
            const uint32_t x = hx * 2, y = hy * 2;
            const float* pos = run.position.pixel(x, y);
            if (pos[3] <= 0.0f || std::abs(pos[2]) > 1e-4f) continue; // the mirror plane only
            const vec3 p(pos[0], pos[1], pos[2]);
            const vec3 v = glm::normalize(p - cam.position);
            const vec3 r = glm::reflect(v, vec3(0, 0, 1));
            const float* hit = run.hit.pixel(hx, hy);
            const float* got = run.ssr.pixel(x, y);
            // Reflectance: the shared formula at the roughness the G-buffer stored (the scene
            // upload clamps material roughness to >= 0.02, so a "mirror" is 0.02, not 0).
            const float roughness = run.normal.pixel(x, y)[3];
            EXPECT_NEAR(roughness, 0.02f, 1e-4f);
            EXPECT_NEAR(got[3],
                        shared::ssrReflectance(-v.z, roughness, settings.f0, settings.maxRoughness),
                        2e-3f);
            const auto box = hitBox(p, r);
            if (box && box->second == 1 && box->first < settings.maxDistance) {
                // The reflected ray enters the box through its -y face, which the camera sees.
                const vec3 h = p + r * box->first;
                const float m = 0.3f;
                if (h.x < kBoxLo.x + m || h.x > kBoxHi.x - m || h.z < kBoxLo.z + m ||
                    h.z > kBoxHi.z - m)
                    continue;
                const vec4 clip = vp * vec4(h, 1.0f);
                const vec2 uv = vec2(clip) / clip.w * 0.5f + 0.5f;
                EXPECT_EQ(hit[2], 1.0f) << "half pixel " << hx << "," << hy;
                const float dx = (hit[0] - uv.x) * float(e.width);
                const float dy = (hit[1] - uv.y) * float(e.height);
                EXPECT_LE(std::sqrt(dx * dx + dy * dy), 1.5f)
                    << "half pixel " << hx << "," << hy << ": hit (" << hit[0] * e.width << ", "
                    << hit[1] * e.height << "), geometry says (" << uv.x * e.width << ", "
                    << uv.y * e.height << ")";
                for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], kRed[c], 0.03f);
                ++boxChecked;
            } else if (!box) {
                // No hit: sky, unless the ray passes behind the box as the camera sees it (then
                // screen space cannot tell; the march may report the box there), or within about
                // a pixel's footprint of its silhouette (5 cm at these distances).
                bool hidden = false;
                for (int i = 1; i <= 200 && !hidden; ++i) {
                    const vec3 q = p + r * (settings.maxDistance * float(i) / 200.0f);
                    const auto occ = hitBox(cam.position, q - cam.position, 0.05f);
                    hidden = occ && occ->first < 1.0f;
                }
                if (hidden) continue;
                EXPECT_EQ(hit[2], 0.0f)
                    << "half pixel " << hx << "," << hy << " p " << p.x << "," << p.y << " r "
                    << r.x << "," << r.y << "," << r.z << " hit uv " << hit[0] * e.width << ","
                    << hit[1] * e.height;
                // The full-resolution pixel (2 hx, 2 hy) is upsampled from half pixels hx - 1..hx,
                // hy - 1..hy (bilinear): next to the box's reflection its colour blends in, so the
                // sky colour is checked where all four are sky.
                bool neighboursSky = true;
                for (uint32_t k = 0; k < 4; ++k)
                    neighboursSky &= run.hit.pixel(hx - (k & 1), hy - (k >> 1))[2] == 0.0f;
                if (!neighboursSky) continue;
                const vec3 want =
                    kWorldAo / shared::kSharedPi *
                    shared::skyAmbientCube(r, sky[0], sky[1], sky[2], sky[3], sky[4], sky[5]);
                for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 0.03f * want[c] + 1e-3f);
                ++skyChecked;
            }
        }
    EXPECT_GE(boxChecked, 30);
    EXPECT_GE(skyChecked, 200);
    // Every 16 x 16 tile that holds a plane pixel was listed, and no other.
    uint32_t reflectiveTiles = 0;
    for (uint32_t ty = 0; ty < (e.height + 15) / 16; ++ty)
        for (uint32_t tx = 0; tx < (e.width + 15) / 16; ++tx) {
            bool any = false;
            for (uint32_t y = ty * 16; y < std::min(e.height, ty * 16 + 16); ++y)
                for (uint32_t x = tx * 16; x < std::min(e.width, tx * 16 + 16); ++x) {
                    const float* pos = run.position.pixel(x, y);
                    any |= pos[3] > 0.0f && std::abs(pos[2]) < 1e-4f;
                }
            reflectiveTiles += any ? 1 : 0;
        }
    EXPECT_EQ(run.tiles, reflectiveTiles);
}

TEST_F(Ssr, RoughDryWorldMarchesNoTile) {
    const SsrRun run = runSsr(ctx(), mirrorAndBox(0.9f), mirrorCamera(), {96, 64}, 0.0f);
    EXPECT_EQ(run.tiles, 0u);
    for (size_t i = 0; i < run.ssr.rgba.size(); ++i) ASSERT_EQ(run.ssr.rgba[i], 0.0f);
}

TEST_F(Ssr, RainMakesTheRoughStreetReflect) {
    const SsrRun run = runSsr(ctx(), mirrorAndBox(0.9f), mirrorCamera(), {96, 64}, 1.0f);
    EXPECT_GT(run.tiles, 0u);
    int reflective = 0, boxHits = 0;
    for (uint32_t y = 0; y < run.hit.height; ++y)
        for (uint32_t x = 0; x < run.hit.width; ++x) {
            const float* h = run.hit.pixel(x, y);
            reflective += h[3] > 0.0f ? 1 : 0;
            boxHits += h[2] > 0.5f ? 1 : 0;
        }
    EXPECT_GT(reflective, int(run.hit.width * run.hit.height) / 3);
    EXPECT_GT(boxHits, 10);
}
