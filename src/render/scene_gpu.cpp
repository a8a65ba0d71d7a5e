#include "render/scene_gpu.h"

#include "core/colour.h"
#include "core/error.h"

#include <cmath>
#include <map>

namespace meridian::render {

namespace {

// Bilinear, wrapping sample of an 8-bit texture at texel-space position (x, y), one channel c.
float sampleTexel(const Texture& t, float x, float y, int c, bool linearize) {
    auto fetch = [&](int ix, int iy) {
        ix = ((ix % int(t.width)) + int(t.width)) % int(t.width);
        iy = ((iy % int(t.height)) + int(t.height)) % int(t.height);
        uint8_t v = t.rgba[(size_t(iy) * t.width + size_t(ix)) * 4 + size_t(c)];
        return linearize && c < 3 ? srgb8ToLinear(v) : float(v) / 255.0f;
    };
    float gx = x - 0.5f, gy = y - 0.5f;
    int x0 = int(std::floor(gx)), y0 = int(std::floor(gy));
    float fx = gx - float(x0), fy = gy - float(y0);
    float a = fetch(x0, y0) * (1 - fx) + fetch(x0 + 1, y0) * fx;
    float b = fetch(x0, y0 + 1) * (1 - fx) + fetch(x0 + 1, y0 + 1) * fx;
    return a * (1 - fy) + b * fy;
}

uint8_t encode(float v, bool srgb, int c) {
    if (srgb && c < 3) return linearToSrgb8(v);
    return uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
}

// One array of `size` x `size` layers with its full mip chain, filtered in linear space (sRGB
// decoded first), so that distant textures average the right colours.
gfx::Image uploadArray(gfx::Context& ctx, const World& world, const std::vector<int>& textures,
                       uint32_t size, bool srgb, const uint8_t fallback[4], const char* name) {
    const uint32_t layers = std::max<uint32_t>(1, uint32_t(textures.size()));
    const uint32_t mips = gfx::mipCount(size, size);
    gfx::Image image =
        gfx::createImage(ctx, {.kind = gfx::ImageKind::Array2D,
                               .format = srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM,
                               .width = size,
                               .height = size,
                               .layers = layers,
                               .mips = mips,
                               .usage = VK_IMAGE_USAGE_SAMPLED_BIT,
                               .name = name});
    // Level 0 in float (linear), then box-filtered down.
    std::vector<std::vector<float>> level(layers, std::vector<float>(size_t(size) * size * 4));
    for (uint32_t l = 0; l < layers; ++l) {
        for (uint32_t y = 0; y < size; ++y)
            for (uint32_t x = 0; x < size; ++x)
                for (int c = 0; c < 4; ++c) {
                    float v;
                    if (textures.empty()) {
                        v = srgb && c < 3 ? srgb8ToLinear(fallback[c]) : fallback[c] / 255.0f;
                    } else {
                        const Texture& t = world.textures[size_t(textures[l])];
                        v = sampleTexel(t, (float(x) + 0.5f) * float(t.width) / float(size),
                                        (float(y) + 0.5f) * float(t.height) / float(size), c, srgb);
                    }
                    level[l][(size_t(y) * size + x) * 4 + size_t(c)] = v;
                }
    }
    uint32_t s = size;
    for (uint32_t mip = 0; mip < mips; ++mip) {
        std::vector<uint8_t> bytes;
        bytes.reserve(size_t(layers) * s * s * 4);
        for (uint32_t l = 0; l < layers; ++l)
            for (size_t i = 0; i < size_t(s) * s * 4; ++i)
                bytes.push_back(encode(level[l][i], srgb, int(i % 4)));
        gfx::uploadImage(ctx, image, bytes.data(), bytes.size(),
                         VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, mip);
        if (s == 1) break;
        const uint32_t h = s / 2;
        for (uint32_t l = 0; l < layers; ++l) {
            std::vector<float> next(size_t(h) * h * 4);
            for (uint32_t y = 0; y < h; ++y)
                for (uint32_t x = 0; x < h; ++x)
                    for (int c = 0; c < 4; ++c) {
                        auto at = [&](uint32_t xx, uint32_t yy) {
                            return level[l][(size_t(yy) * s + xx) * 4 + size_t(c)];
                        };
                        next[(size_t(y) * h + x) * 4 + size_t(c)] =
                            0.25f * (at(2 * x, 2 * y) + at(2 * x + 1, 2 * y) +
                                     at(2 * x, 2 * y + 1) + at(2 * x + 1, 2 * y + 1));
                    }
            level[l] = std::move(next);
        }
        s = h;
    }
    return image;
}

uint32_t pickTextureSize(const World& world, const std::vector<int>& used) {
    uint32_t largest = 4;
    for (int t : used)
        largest =
            std::max({largest, world.textures[size_t(t)].width, world.textures[size_t(t)].height});
    uint32_t size = 4;
    while (size < largest && size < 512) size *= 2;
    return size;
}

} // namespace

SceneGpu createSceneGpu(gfx::Context& ctx, const World& world, const FlatScene& flat) {
    if (flat.indices.empty() || flat.positions.empty())
        fail("scene: the world has no triangles to render");
    SceneGpu scene;
    scene.bounds = flat.bounds;
    scene.indexCount = uint32_t(flat.indices.size());

    std::vector<GpuVertex> vertices(flat.positions.size());
    for (size_t i = 0; i < vertices.size(); ++i) {
        vertices[i].position = flat.positions[i];
        vertices[i].normal = i < flat.normals.size() ? flat.normals[i] : vec3(0, 0, 1);
        vertices[i].tangent = i < flat.tangents.size() ? flat.tangents[i] : vec4(1, 0, 0, 1);
        vertices[i].uv = i < flat.uvs.size() ? flat.uvs[i] : vec2(0.0f);
    }

    // Texture layers: each texture used as a base colour gets a layer of the sRGB array, each
    // used as a normal map a layer of the linear one.
    std::map<int, int> baseLayer, normalLayer;
    std::vector<int> baseList, normalList;
    auto layerOf = [&](int tex, std::map<int, int>& map, std::vector<int>& list) {
        if (tex < 0 || size_t(tex) >= world.textures.size()) return -1;
        const Texture& t = world.textures[size_t(tex)];
        if (t.width == 0 || t.height == 0 || t.rgba.size() != size_t(t.width) * t.height * 4)
            return -1;
        auto [it, added] = map.emplace(tex, int(list.size()));
        if (added) list.push_back(tex);
        return it->second;
    };
    std::vector<GpuMaterial> materials(std::max<size_t>(1, world.materials.size()));
    for (size_t i = 0; i < world.materials.size(); ++i) {
        const Material& m = world.materials[i];
        materials[i].baseColor = m.baseColor;
        materials[i].params = vec4(std::clamp(m.roughness, 0.02f, 1.0f), m.metallic, m.normalScale,
                                   std::max(m.alphaCutoff, 0.0f));
        scene.alphaMasked = scene.alphaMasked || m.alphaCutoff > 0.0f;
        materials[i].layers = glm::ivec4(layerOf(m.baseColorTexture, baseLayer, baseList),
                                         layerOf(m.normalTexture, normalLayer, normalList), 0, 0);
    }
    if (world.materials.empty()) {
        materials[0].baseColor = vec4(0.8f, 0.8f, 0.8f, 1.0f);
        materials[0].params = vec4(0.8f, 0.0f, 1.0f, 0.0f);
        materials[0].layers = glm::ivec4(-1, -1, 0, 0);
    }
    for (size_t t = 0; t < flat.triangleMaterial.size(); ++t)
        if (flat.triangleMaterial[t] >= materials.size())
            fail("scene: triangle {} uses material {}, but the world has {} materials", t,
                 flat.triangleMaterial[t], world.materials.size());
    std::vector<uint32_t> triangleMaterial = flat.triangleMaterial;
    triangleMaterial.resize(flat.indices.size() / 3, 0u);

    scene.vertices = gfx::createBufferWithData(ctx,
                                               {.size = vertices.size() * sizeof(GpuVertex),
                                                .usage = VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                                                .name = "scene vertices"},
                                               vertices.data());
    scene.indices = gfx::createBufferWithData(ctx,
                                              {.size = flat.indices.size() * sizeof(uint32_t),
                                               .usage = VK_BUFFER_USAGE_INDEX_BUFFER_BIT,
                                               .name = "scene indices"},
                                              flat.indices.data());
    scene.materials = gfx::createBufferWithData(ctx,
                                                {.size = materials.size() * sizeof(GpuMaterial),
                                                 .usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                                 .name = "materials"},
                                                materials.data());
    scene.triangleMaterials =
        gfx::createBufferWithData(ctx,
                                  {.size = triangleMaterial.size() * sizeof(uint32_t),
                                   .usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                   .name = "triangle materials"},
                                  triangleMaterial.data());

    std::vector<int> all = baseList;
    all.insert(all.end(), normalList.begin(), normalList.end());
    scene.textureSize = pickTextureSize(world, all);
    const uint8_t white[4] = {255, 255, 255, 255};
    const uint8_t flatNormal[4] = {128, 128, 255, 255};
    scene.baseColorTextures =
        uploadArray(ctx, world, baseList, scene.textureSize, true, white, "base colour textures");
    scene.normalTextures = uploadArray(ctx, world, normalList, scene.textureSize, false, flatNormal,
                                       "normal textures");
    scene.sampler = gfx::createSampler(ctx, {.filter = VK_FILTER_LINEAR,
                                             .mipmap = VK_SAMPLER_MIPMAP_MODE_LINEAR,
                                             .address = VK_SAMPLER_ADDRESS_MODE_REPEAT,
                                             .name = "material sampler"});
    return scene;
}

void destroy(gfx::Context& ctx, SceneGpu& scene) {
    gfx::destroyBuffer(ctx, scene.vertices);
    gfx::destroyBuffer(ctx, scene.indices);
    gfx::destroyBuffer(ctx, scene.materials);
    gfx::destroyBuffer(ctx, scene.triangleMaterials);
    gfx::destroyImage(ctx, scene.baseColorTextures);
    gfx::destroyImage(ctx, scene.normalTextures);
    gfx::destroySampler(ctx, scene.sampler);
    scene = {};
}

} // namespace meridian::render
