#include "core/world.h"

#include "shaders/shared/alpha.h"

#include <cmath>

namespace meridian {

Aabb World::bounds() const {
    Aabb box;
    for (const Instance& inst : instances) {
        const Mesh& mesh = meshes[inst.mesh];
        for (const vec3& p : mesh.positions) box.extend(vec3(inst.transform * vec4(p, 1.0f)));
    }
    return box;
}

size_t World::triangleCount() const {
    size_t n = 0;
    for (const Instance& inst : instances) n += meshes[inst.mesh].indices.size() / 3;
    return n;
}

FlatScene flatten(const World& world) {
    FlatScene flat;
    for (const Instance& inst : world.instances) {
        const Mesh& mesh = world.meshes[inst.mesh];
        const mat3 normalMatrix = glm::transpose(glm::inverse(mat3(inst.transform)));
        // A mirroring transform flips the winding; keep triangles counter-clockwise from the front.
        const bool flip = glm::determinant(mat3(inst.transform)) < 0.0f;
        const uint32_t base = static_cast<uint32_t>(flat.positions.size());
        for (size_t i = 0; i < mesh.positions.size(); ++i) {
            vec3 p = vec3(inst.transform * vec4(mesh.positions[i], 1.0f));
            flat.positions.push_back(p);
            flat.bounds.extend(p);
            vec3 n = i < mesh.normals.size() ? normalMatrix * mesh.normals[i] : vec3(0, 0, 1);
            float len = glm::length(n);
            flat.normals.push_back(len > 0.0f ? n / len : vec3(0, 0, 1));
            vec4 t = i < mesh.tangents.size() ? mesh.tangents[i] : vec4(1, 0, 0, 1);
            vec3 tw = mat3(inst.transform) * vec3(t);
            float tl = glm::length(tw);
            flat.tangents.push_back(vec4(tl > 0.0f ? tw / tl : vec3(1, 0, 0), flip ? -t.w : t.w));
            flat.uvs.push_back(i < mesh.uvs.size() ? mesh.uvs[i] : vec2(0.0f));
        }
        for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
            uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
            if (flip) std::swap(b, c);
            flat.indices.push_back(base + a);
            flat.indices.push_back(base + b);
            flat.indices.push_back(base + c);
            flat.triangleMaterial.push_back(mesh.material);
        }
    }
    return flat;
}

namespace {
float srgbToLinear(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}
} // namespace

vec3 sampleBaseColor(const World& world, uint32_t material, vec2 uv) {
    if (material >= world.materials.size()) return vec3(0.8f);
    const Material& m = world.materials[material];
    vec3 color = vec3(m.baseColor);
    if (m.baseColorTexture < 0 || m.baseColorTexture >= static_cast<int>(world.textures.size()))
        return color;
    const Texture& tex = world.textures[m.baseColorTexture];
    if (tex.width == 0 || tex.height == 0) return color;
    float x = (uv.x - std::floor(uv.x)) * tex.width - 0.5f;
    float y = (uv.y - std::floor(uv.y)) * tex.height - 0.5f;
    int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    float fx = x - x0, fy = y - y0;
    auto texel = [&](int xi, int yi) {
        xi = ((xi % int(tex.width)) + int(tex.width)) % int(tex.width);
        yi = ((yi % int(tex.height)) + int(tex.height)) % int(tex.height);
        const uint8_t* p = &tex.rgba[(size_t(yi) * tex.width + xi) * 4];
        vec3 c(p[0] / 255.0f, p[1] / 255.0f, p[2] / 255.0f);
        if (tex.srgb) c = vec3(srgbToLinear(c.x), srgbToLinear(c.y), srgbToLinear(c.z));
        return c;
    };
    vec3 c = glm::mix(glm::mix(texel(x0, y0), texel(x0 + 1, y0), fx),
                      glm::mix(texel(x0, y0 + 1), texel(x0 + 1, y0 + 1), fx), fy);
    return color * c;
}

bool alphaCovers(const World& world, uint32_t material, vec2 uv) {
    if (material >= world.materials.size()) return true;
    const Material& m = world.materials[material];
    if (!(m.alphaCutoff > 0.0f)) return true;
    float texAlpha = 1.0f;
    if (m.baseColorTexture >= 0 && m.baseColorTexture < static_cast<int>(world.textures.size())) {
        const Texture& tex = world.textures[m.baseColorTexture];
        if (tex.width > 0 && tex.height > 0 &&
            tex.rgba.size() == size_t(tex.width) * tex.height * 4) {
            // Bilinear with wrap, texel centres at half-integers, as the GPU's linear sampler.
            float x = (uv.x - std::floor(uv.x)) * tex.width - 0.5f;
            float y = (uv.y - std::floor(uv.y)) * tex.height - 0.5f;
            int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
            float fx = x - x0, fy = y - y0;
            auto texel = [&](int xi, int yi) {
                xi = ((xi % int(tex.width)) + int(tex.width)) % int(tex.width);
                yi = ((yi % int(tex.height)) + int(tex.height)) % int(tex.height);
                return tex.rgba[(size_t(yi) * tex.width + xi) * 4 + 3] / 255.0f;
            };
            texAlpha = glm::mix(glm::mix(texel(x0, y0), texel(x0 + 1, y0), fx),
                                glm::mix(texel(x0, y0 + 1), texel(x0 + 1, y0 + 1), fx), fy);
        }
    }
    return shared::alphaKeeps(m.baseColor.w, texAlpha, m.alphaCutoff);
}

} // namespace meridian
