// glTF 2.0 writing through tinygltf 2.7's serializer: one buffer (the GLB BIN chunk, or a base64
// data URI in a .gltf), textures embedded as PNG in that buffer, lights as KHR_lights_punctual.
// The file is built in memory and written with writeFileAtomic, so no half file is ever left.
#include "core/error.h"
#include "core/file.h"
#include "scene/scene.h"

#include <stb/stb_image_write.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

namespace meridian::scene {

namespace {

// The inverse of the loader's axis change (gltf.cpp): (x, y, z)_meridian -> (x, z, -y)_gltf, a
// -90 degree rotation about +X, so Meridian's up (+Z) becomes glTF's up (+Y).
const mat4 kMeridianToGltf{vec4(1, 0, 0, 0), vec4(0, 0, -1, 0), vec4(0, 1, 0, 0), vec4(0, 0, 0, 1)};
const mat4 kGltfToMeridian = glm::transpose(kMeridianToGltf);

vec3 toGltf(const vec3& v) {
    return {v.x, v.z, -v.y};
}

bool finite(const vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

class Writer {
  public:
    Writer(const World& world, std::string name) : w_(world), name_(std::move(name)) {}

    tinygltf::Model build() {
        m_.asset.version = "2.0";
        m_.asset.generator = "Meridian";
        m_.defaultScene = 0;
        m_.scenes.emplace_back();
        textures();
        materials();
        meshes();
        instances();
        lights();
        spawns();
        if (!bin_.empty()) {
            tinygltf::Buffer buffer;
            buffer.data = std::move(bin_);
            m_.buffers.push_back(std::move(buffer));
        }
        return std::move(m_);
    }

  private:
    const World& w_;
    std::string name_;
    tinygltf::Model m_;
    std::vector<unsigned char> bin_;
    bool emissiveStrengthUsed_ = false;

    // Appends bytes to the single buffer as a new view, 4-byte aligned (glTF 2.0, 3.6.2.4:
    // accessor offsets must be multiples of the component size).
    int addView(const void* data, size_t bytes, int target) {
        while (bin_.size() % 4 != 0) bin_.push_back(0);
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = bin_.size();
        view.byteLength = bytes;
        view.target = target;
        const auto* p = static_cast<const unsigned char*>(data);
        bin_.insert(bin_.end(), p, p + bytes);
        m_.bufferViews.push_back(view);
        return int(m_.bufferViews.size() - 1);
    }

    int addAccessor(int view, int componentType, int type, size_t count,
                    std::vector<double> minValues = {}, std::vector<double> maxValues = {}) {
        tinygltf::Accessor a;
        a.bufferView = view;
        a.byteOffset = 0;
        a.componentType = componentType;
        a.type = type;
        a.count = count;
        a.minValues = std::move(minValues);
        a.maxValues = std::move(maxValues);
        m_.accessors.push_back(std::move(a));
        return int(m_.accessors.size() - 1);
    }

    void textures() {
        if (w_.textures.empty()) return;
        tinygltf::Sampler sampler; // bilinear with mipmaps, repeat: what the renderer does
        sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
        sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
        m_.samplers.push_back(sampler);
        for (size_t i = 0; i < w_.textures.size(); ++i) {
            const Texture& tex = w_.textures[i];
            if (tex.width == 0 || tex.height == 0 ||
                tex.width > uint32_t(std::numeric_limits<int>::max() / 4) ||
                tex.rgba.size() != size_t(tex.width) * tex.height * 4)
                fail("{}: texture {} ({}x{}) has {} bytes, not width * height * 4", name_, i,
                     tex.width, tex.height, tex.rgba.size());
            std::vector<unsigned char> png;
            auto sink = [](void* ctx, void* data, int size) {
                auto* out = static_cast<std::vector<unsigned char>*>(ctx);
                const auto* p = static_cast<const unsigned char*>(data);
                out->insert(out->end(), p, p + size);
            };
            if (!stbi_write_png_to_func(sink, &png, int(tex.width), int(tex.height), 4,
                                        tex.rgba.data(), int(tex.width) * 4))
                fail("{}: texture {}: PNG encoding failed", name_, i);
            tinygltf::Image image;
            image.name = tex.name;
            image.mimeType = "image/png";
            image.bufferView = addView(png.data(), png.size(), 0);
            m_.images.push_back(std::move(image));
            tinygltf::Texture t;
            t.name = tex.name;
            t.sampler = 0;
            t.source = int(i);
            m_.textures.push_back(std::move(t));
        }
    }

    int textureRef(int index, const std::string& where) const {
        if (index < 0) return -1;
        if (size_t(index) >= w_.textures.size())
            fail("{}: {} refers to texture {} of {}", name_, where, index, w_.textures.size());
        return index;
    }

    void materials() {
        for (size_t i = 0; i < w_.materials.size(); ++i) {
            const Material& mat = w_.materials[i];
            const std::string where = fmt::format("material {}", i);
            tinygltf::Material out;
            out.name = mat.name;
            out.pbrMetallicRoughness.baseColorFactor = {mat.baseColor.x, mat.baseColor.y,
                                                        mat.baseColor.z, mat.baseColor.w};
            out.pbrMetallicRoughness.metallicFactor = mat.metallic;
            out.pbrMetallicRoughness.roughnessFactor = mat.roughness;
            out.pbrMetallicRoughness.baseColorTexture.index =
                textureRef(mat.baseColorTexture, where + " baseColorTexture");
            out.pbrMetallicRoughness.metallicRoughnessTexture.index =
                textureRef(mat.metallicRoughnessTexture, where + " metallicRoughnessTexture");
            out.normalTexture.index = textureRef(mat.normalTexture, where + " normalTexture");
            out.normalTexture.scale = mat.normalScale;
            out.emissiveTexture.index = textureRef(mat.emissiveTexture, where + " emissiveTexture");
            // glTF caps emissiveFactor at 1; a brighter emissive moves its peak into
            // KHR_materials_emissive_strength.
            const float peak = std::max({mat.emissive.x, mat.emissive.y, mat.emissive.z});
            vec3 factor = mat.emissive;
            float strength = mat.emissiveStrength;
            if (peak > 1.0f) {
                factor /= peak;
                strength *= peak;
            }
            out.emissiveFactor = {factor.x, factor.y, factor.z};
            if (strength != 1.0f && peak > 0.0f) {
                tinygltf::Value::Object ext;
                ext["emissiveStrength"] = tinygltf::Value(double(strength));
                out.extensions["KHR_materials_emissive_strength"] = tinygltf::Value(ext);
                emissiveStrengthUsed_ = true;
            }
            out.doubleSided = mat.doubleSided;
            if (mat.alphaCutoff > 0.0f) {
                out.alphaMode = "MASK";
                out.alphaCutoff = mat.alphaCutoff;
            }
            m_.materials.push_back(std::move(out));
        }
        if (emissiveStrengthUsed_) m_.extensionsUsed.push_back("KHR_materials_emissive_strength");
    }

    void meshes() {
        for (size_t i = 0; i < w_.meshes.size(); ++i) {
            const Mesh& mesh = w_.meshes[i];
            const std::string where = fmt::format("mesh {}", i);
            const size_t n = mesh.positions.size();
            if (n == 0 || mesh.indices.empty() || mesh.indices.size() % 3 != 0)
                fail("{}: {}: {} vertices and {} indices do not make triangles", name_, where, n,
                     mesh.indices.size());
            for (uint32_t index : mesh.indices)
                if (index >= n)
                    fail("{}: {}: index {} beyond vertex count {}", name_, where, index, n);
            if (!w_.materials.empty() && mesh.material >= w_.materials.size())
                fail("{}: {}: material {} does not exist ({} materials)", name_, where,
                     mesh.material, w_.materials.size());

            tinygltf::Primitive prim;
            prim.mode = TINYGLTF_MODE_TRIANGLES;
            prim.material = w_.materials.empty() ? -1 : int(mesh.material);

            std::vector<float> data(n * 3);
            vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
            for (size_t v = 0; v < n; ++v) {
                if (!finite(mesh.positions[v]))
                    fail("{}: {}: vertex {} has a non-finite position", name_, where, v);
                const vec3 p = toGltf(mesh.positions[v]);
                lo = glm::min(lo, p);
                hi = glm::max(hi, p);
                std::memcpy(&data[v * 3], &p, sizeof(p));
            }
            // POSITION needs min and max (glTF 2.0, 3.7.2.1).
            int view = addView(data.data(), data.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER);
            prim.attributes["POSITION"] =
                addAccessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n,
                            {lo.x, lo.y, lo.z}, {hi.x, hi.y, hi.z});

            const bool hasNormals = mesh.normals.size() == n;
            if (hasNormals) {
                for (size_t v = 0; v < n; ++v) {
                    vec3 nrm = toGltf(mesh.normals[v]);
                    const float len = glm::length(nrm);
                    nrm = len > 0.0f && std::isfinite(len) ? nrm / len : vec3(0, 1, 0);
                    std::memcpy(&data[v * 3], &nrm, sizeof(nrm));
                }
                view = addView(data.data(), data.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER);
                prim.attributes["NORMAL"] =
                    addAccessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n);
            }
            if (hasNormals && mesh.tangents.size() == n) {
                std::vector<float> tan(n * 4);
                for (size_t v = 0; v < n; ++v) {
                    vec3 t = toGltf(vec3(mesh.tangents[v]));
                    const float len = glm::length(t);
                    t = len > 0.0f && std::isfinite(len) ? t / len : vec3(1, 0, 0);
                    const vec4 out(t, mesh.tangents[v].w < 0.0f ? -1.0f : 1.0f);
                    std::memcpy(&tan[v * 4], &out, sizeof(out));
                }
                view = addView(tan.data(), tan.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER);
                prim.attributes["TANGENT"] =
                    addAccessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, n);
            }
            if (mesh.uvs.size() == n) {
                std::vector<float> uv(n * 2);
                for (size_t v = 0; v < n; ++v) {
                    const vec2 t = mesh.uvs[v];
                    uv[v * 2] = std::isfinite(t.x) ? t.x : 0.0f;
                    uv[v * 2 + 1] = std::isfinite(t.y) ? t.y : 0.0f;
                }
                view = addView(uv.data(), uv.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER);
                prim.attributes["TEXCOORD_0"] =
                    addAccessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, n);
            }
            view = addView(mesh.indices.data(), mesh.indices.size() * 4,
                           TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
            prim.indices = addAccessor(view, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                       TINYGLTF_TYPE_SCALAR, mesh.indices.size());
            tinygltf::Mesh out;
            out.name = mesh.name;
            out.primitives.push_back(std::move(prim));
            m_.meshes.push_back(std::move(out));
        }
    }

    static std::vector<double> columnMajor(const mat4& m) {
        std::vector<double> out(16);
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) out[c * 4 + r] = m[c][r];
        return out;
    }

    void addNode(tinygltf::Node node, const mat4& gltfMatrix) {
        if (gltfMatrix != mat4(1.0f)) node.matrix = columnMajor(gltfMatrix);
        m_.scenes[0].nodes.push_back(int(m_.nodes.size()));
        m_.nodes.push_back(std::move(node));
    }

    void instances() {
        for (size_t i = 0; i < w_.instances.size(); ++i) {
            const Instance& inst = w_.instances[i];
            if (inst.mesh >= w_.meshes.size())
                fail("{}: instance {}: mesh {} does not exist ({} meshes)", name_, i, inst.mesh,
                     w_.meshes.size());
            for (int c = 0; c < 4; ++c)
                if (!std::isfinite(inst.transform[c].x) || !std::isfinite(inst.transform[c].y) ||
                    !std::isfinite(inst.transform[c].z) || !std::isfinite(inst.transform[c].w))
                    fail("{}: instance {}: non-finite transform", name_, i);
            tinygltf::Node node;
            node.mesh = int(inst.mesh);
            // Mesh data was written in glTF axes, so the transform is conjugated.
            addNode(node, kMeridianToGltf * inst.transform * kGltfToMeridian);
        }
    }

    void lights() {
        for (size_t i = 0; i < w_.lights.size(); ++i) {
            const Light& light = w_.lights[i];
            if (!finite(light.position) || !finite(light.direction) || !finite(light.color))
                fail("{}: light {}: non-finite position, direction or colour", name_, i);
            tinygltf::Light out;
            out.type = light.type == Light::Type::Spot ? "spot" : "point";
            out.color = {light.color.x, light.color.y, light.color.z};
            out.intensity = light.intensity;
            out.range = light.range;
            if (light.type == Light::Type::Spot) {
                out.spot.innerConeAngle = light.innerConeAngle;
                out.spot.outerConeAngle = light.outerConeAngle;
            }
            m_.lights.push_back(std::move(out));

            // KHR_lights_punctual lights shine along their node's -Z: build a rigid frame whose
            // -Z is the light's direction, in glTF axes.
            vec3 dir = toGltf(light.direction);
            const float len = glm::length(dir);
            dir = len > 0.0f ? dir / len : vec3(0, -1, 0);
            const vec3 z = -dir;
            const vec3 helper = std::fabs(z.y) < 0.99f ? vec3(0, 1, 0) : vec3(1, 0, 0);
            const vec3 x = glm::normalize(glm::cross(helper, z));
            const vec3 y = glm::cross(z, x);
            const mat4 frame(vec4(x, 0), vec4(y, 0), vec4(z, 0), vec4(toGltf(light.position), 1));
            tinygltf::Node node;
            node.name = fmt::format("light{}", i);
            tinygltf::Value::Object ext;
            ext["light"] = tinygltf::Value(int(i));
            node.extensions["KHR_lights_punctual"] = tinygltf::Value(ext);
            addNode(std::move(node), frame);
        }
    }

    // Spawn points as empty nodes named "meridian_spawn..." (docs/gltf.md), so they load back.
    void spawns() {
        for (size_t i = 0; i < w_.spawns.size(); ++i) {
            const SpawnPoint& spawn = w_.spawns[i];
            if (!finite(spawn.position)) fail("{}: spawn point {}: non-finite position", name_, i);
            tinygltf::Node node;
            node.name = spawn.name.rfind("meridian_spawn", 0) == 0
                            ? spawn.name
                            : fmt::format("meridian_spawn_{}",
                                          spawn.name.empty() ? std::to_string(i) : spawn.name);
            const vec3 p = toGltf(spawn.position);
            node.translation = {p.x, p.y, p.z};
            m_.scenes[0].nodes.push_back(int(m_.nodes.size()));
            m_.nodes.push_back(std::move(node));
        }
    }
};

} // namespace

void saveGltf(const World& world, const std::filesystem::path& path) {
    const std::string name = path.string();
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (ext != ".glb" && ext != ".gltf") fail("{}: the output must end in .glb or .gltf", name);
    const bool binary = ext == ".glb";
    const tinygltf::Model model = Writer(world, name).build();
    tinygltf::TinyGLTF writer;
    std::ostringstream out;
    if (!writer.WriteGltfSceneToStream(&model, out, !binary, binary))
        fail("{}: tinygltf could not serialize the scene", name);
    const std::string bytes = out.str();
    if (bytes.size() > std::numeric_limits<uint32_t>::max())
        fail("{}: {} bytes is larger than the 4 GiB glTF limit", name, bytes.size());
    ensureParentDir(path);
    writeFileAtomic(path, bytes);
}

} // namespace meridian::scene
