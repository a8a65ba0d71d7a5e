// glTF 2.0 loading. tinygltf 2.7 parses the JSON, the GLB container, data URIs and external
// files; everything that is read out of a buffer is validated here first (tinygltf does not
// check accessors against their buffer views), so a malformed file gives one Error naming the
// file and the problem instead of an out-of-bounds read. docs/gltf.md lists what is supported.
#include "core/error.h"
#include "core/file.h"
#include "core/log.h"
#include "scene/scene.h"

#include <draco/compression/decode.h>
#include <glm/gtc/quaternion.hpp>
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>
#include <stb/stb_image.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <string_view>
#include <utility>

namespace meridian::scene {

namespace {

// glTF is Y-up with +Z toward the viewer; Meridian is Z-up with +Y north. One fixed rotation of
// +90 degrees about +X maps (x, y, z)_gltf to (x, -z, y)_meridian: glTF's up (+Y) becomes +Z and
// glTF's front (+Z) becomes south (-Y). gltf_write.cpp applies the inverse.
const mat4 kGltfToMeridian{vec4(1, 0, 0, 0), vec4(0, 0, 1, 0), vec4(0, -1, 0, 0), vec4(0, 0, 0, 1)};
const mat4 kMeridianToGltf = glm::transpose(kGltfToMeridian);

vec3 toMeridian(const vec3& v) {
    return {v.x, -v.z, v.y};
}

// Limits that keep a hostile file from allocating without bound: an accessor without a buffer
// view is all zeros and costs no file bytes, and an image header can claim any size.
constexpr size_t kMaxZeroAccessorElements = size_t(1) << 24;
constexpr uint64_t kMaxImagePixels = uint64_t(1) << 26; // 8192 x 8192

constexpr uint32_t kGlbMagic = 0x46546C67;     // "glTF"
constexpr uint32_t kGlbChunkJson = 0x4E4F534A; // "JSON"
constexpr uint32_t kGlbChunkBin = 0x004E4942;  // "BIN\0"

// Extensions this loader honours; any other in extensionsUsed/Required is reported once.
// KHR_mesh_quantization only widens the component types an attribute may have (integers,
// normalized or not), which readAccessor reads for every attribute anyway.
const std::set<std::string> kSupportedExtensions = {
    "KHR_lights_punctual",   "KHR_materials_emissive_strength", "KHR_texture_transform",
    "KHR_mesh_quantization", "KHR_draco_mesh_compression",      "EXT_meshopt_compression"};

uint32_t readU32(const uint8_t* p) {
    uint32_t v;
    std::memcpy(&v, p, 4);
    return v; // GLB is little-endian, as is every machine Meridian runs on
}

// tinygltf's messages end in newlines and may hold several lines: make them one line.
std::string oneLine(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    std::string out;
    for (char c : text) {
        if (c == '\n')
            out += "; ";
        else
            out += c;
    }
    return out;
}

// Where external URIs may be read from, handed to tinygltf's file-system callbacks.
struct FileAccess {
    bool memory = false; // loading from memory: every external URI is refused
    std::string baseDir; // absolute folder of the .gltf/.glb
};

bool fsFileExists(const std::string& path, void* user) {
    const auto* access = static_cast<const FileAccess*>(user);
    // In memory mode say yes, so that fsReadWholeFile can refuse the URI with a clear reason.
    if (access->memory) return true;
    // tinygltf also searches the current folder; only the file's own folder counts.
    const std::string prefix = access->baseDir.empty() || access->baseDir.back() != '/'
                                   ? access->baseDir + "/"
                                   : access->baseDir;
    if (path.rfind(prefix, 0) != 0) return false;
    std::error_code ec;
    return std::filesystem::is_regular_file(path, ec);
}

std::string fsExpandFilePath(const std::string& path, void*) {
    return path;
}

bool fsReadWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                     void* user) {
    const auto* access = static_cast<const FileAccess*>(user);
    if (access->memory) {
        *err = "external URIs are refused when loading from memory";
        return false;
    }
    try {
        *out = readFile(path);
        return true;
    } catch (const std::exception& e) {
        *err = e.what();
        return false;
    }
}

bool fsWriteWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&,
                      void*) {
    *err = "the loader writes no files";
    return false;
}

// Decodes PNG/JPEG bytes to RGBA8 with stb_image, refusing absurd sizes before allocating.
bool decodeRgba8(const uint8_t* data, size_t size, int& width, int& height,
                 std::vector<uint8_t>& rgba, std::string& why) {
    if (size == 0) {
        why = "no image data";
        return false;
    }
    if (size > size_t(std::numeric_limits<int>::max())) {
        why = "image data larger than 2 GiB";
        return false;
    }
    int w = 0, h = 0, channels = 0;
    if (!stbi_info_from_memory(data, int(size), &w, &h, &channels)) {
        const char* reason = stbi_failure_reason();
        why = fmt::format("cannot decode image ({})", reason ? reason : "unknown format");
        return false;
    }
    if (w <= 0 || h <= 0 || uint64_t(w) * uint64_t(h) > kMaxImagePixels) {
        why = fmt::format("image of {}x{} pixels is larger than the limit of {} pixels", w, h,
                          kMaxImagePixels);
        return false;
    }
    unsigned char* pixels = stbi_load_from_memory(data, int(size), &w, &h, &channels, 4);
    if (!pixels) {
        const char* reason = stbi_failure_reason();
        why = fmt::format("cannot decode image ({})", reason ? reason : "unknown format");
        return false;
    }
    width = w;
    height = h;
    rgba.assign(pixels, pixels + size_t(w) * size_t(h) * 4);
    stbi_image_free(pixels);
    return true;
}

// tinygltf's image callback. Images held in a buffer view are left for Loader::image(): tinygltf
// 2.7 hands over a pointer into the buffer without checking the view against the buffer.
bool loadImageCallback(tinygltf::Image* image, const int index, std::string* err, std::string*, int,
                       int, const unsigned char* bytes, int size, void*) {
    if (image->bufferView >= 0) return true;
    std::string why;
    if (!decodeRgba8(bytes, size_t(std::max(size, 0)), image->width, image->height, image->image,
                     why)) {
        if (err) *err += fmt::format("image {}: {}", index, why);
        return false;
    }
    image->component = 4;
    image->bits = 8;
    image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    return true;
}

// Checks the GLB container (https://registry.khronos.org/glTF/specs/2.0/glTF-2.0.html#glb-file-
// format-specification) and returns the number of bytes it claims, so that messages can say
// exactly what is wrong before tinygltf sees it.
size_t checkGlb(std::span<const uint8_t> bytes, const std::string& name) {
    if (bytes.size() < 12)
        fail("{}: truncated GLB: {} bytes, the header alone is 12", name, bytes.size());
    if (readU32(bytes.data()) != kGlbMagic)
        fail("{}: bad GLB magic (the file does not start with \"glTF\")", name);
    const uint32_t version = readU32(bytes.data() + 4);
    if (version != 2) fail("{}: GLB version {} is not supported (only 2)", name, version);
    const uint32_t length = readU32(bytes.data() + 8);
    if (length > bytes.size())
        fail("{}: truncated GLB: the header says {} bytes, the file has {}", name, length,
             bytes.size());
    if (length < 20) fail("{}: bad GLB length {}: too short for a JSON chunk", name, length);
    if (length < bytes.size())
        logWarn("{}: {} bytes after the end of the GLB data are ignored", name,
                bytes.size() - length);
    const uint32_t jsonLength = readU32(bytes.data() + 12);
    if (readU32(bytes.data() + 16) != kGlbChunkJson)
        fail("{}: bad GLB: the first chunk is not JSON", name);
    if (jsonLength == 0) fail("{}: bad GLB: the JSON chunk is empty", name);
    if (uint64_t(jsonLength) + 20 > length)
        fail("{}: truncated GLB: the JSON chunk of {} bytes runs past the end ({} bytes)", name,
             jsonLength, length);
    const uint64_t binStart = uint64_t(jsonLength) + 20;
    if (binStart < length) {
        if (binStart + 8 > length)
            fail("{}: truncated GLB: {} stray bytes after the JSON chunk", name, length - binStart);
        const uint32_t binLength = readU32(bytes.data() + binStart);
        if (readU32(bytes.data() + binStart + 4) != kGlbChunkBin)
            fail("{}: bad GLB: the second chunk is not BIN", name);
        if (binStart + 8 + binLength > length)
            fail("{}: truncated GLB: the BIN chunk of {} bytes runs past the end ({} bytes)", name,
                 binLength, length);
    }
    return length;
}

size_t componentCount(int type) {
    switch (type) {
    case TINYGLTF_TYPE_SCALAR:
        return 1;
    case TINYGLTF_TYPE_VEC2:
        return 2;
    case TINYGLTF_TYPE_VEC3:
        return 3;
    case TINYGLTF_TYPE_VEC4:
        return 4;
    default:
        return 0; // matrices are never vertex data Meridian reads
    }
}

size_t componentSize(int componentType) {
    switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
        return 4;
    default:
        return 0; // tinygltf's DOUBLE (5130) is not glTF 2.0
    }
}

// One component as a double; normalized integers map to [0, 1] or [-1, 1] (glTF 2.0, 3.11).
double readComponent(const uint8_t* p, int componentType, bool normalized) {
    switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
        int8_t v;
        std::memcpy(&v, p, 1);
        return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return normalized ? p[0] / 255.0 : p[0];
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
        int16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        uint32_t v;
        std::memcpy(&v, p, 4);
        return v;
    }
    default: {
        float v;
        std::memcpy(&v, p, 4);
        return v;
    }
    }
}

bool finite(const vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Lengyel, "Computing Tangent Space Basis Vectors for an Arbitrary Mesh" (2001): per-triangle
// tangents from the UV gradients, summed per vertex, Gram-Schmidt against the normal; w is the
// handedness, so that bitangent = cross(normal, tangent) * w as glTF defines it.
std::vector<vec4> generateTangents(const Mesh& mesh) {
    const size_t n = mesh.positions.size();
    std::vector<vec3> tan(n, vec3(0.0f)), bitan(n, vec3(0.0f));
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1], i2 = mesh.indices[t + 2];
        const vec3 e1 = mesh.positions[i1] - mesh.positions[i0];
        const vec3 e2 = mesh.positions[i2] - mesh.positions[i0];
        const vec2 d1 = mesh.uvs[i1] - mesh.uvs[i0];
        const vec2 d2 = mesh.uvs[i2] - mesh.uvs[i0];
        const float det = d1.x * d2.y - d2.x * d1.y;
        if (!(std::fabs(det) > 1e-12f)) continue;
        const float r = 1.0f / det;
        const vec3 sdir = (e1 * d2.y - e2 * d1.y) * r;
        const vec3 tdir = (e2 * d1.x - e1 * d2.x) * r;
        if (!finite(sdir) || !finite(tdir)) continue;
        for (uint32_t i : {i0, i1, i2}) {
            tan[i] += sdir;
            bitan[i] += tdir;
        }
    }
    std::vector<vec4> out(n);
    for (size_t i = 0; i < n; ++i) {
        const vec3& nrm = mesh.normals[i];
        vec3 t = tan[i] - nrm * glm::dot(nrm, tan[i]);
        float len = glm::length(t);
        if (!(len > 1e-20f) || !std::isfinite(len)) {
            // No UV gradient here: any unit vector perpendicular to the normal.
            t = std::fabs(nrm.x) < 0.9f ? glm::cross(nrm, vec3(1, 0, 0))
                                        : glm::cross(nrm, vec3(0, 1, 0));
            len = glm::length(t);
        }
        t /= len;
        const float w = glm::dot(glm::cross(nrm, t), bitan[i]) < 0.0f ? -1.0f : 1.0f;
        out[i] = vec4(t, w);
    }
    return out;
}

// Spawn points (docs/gltf.md): a node named "meridian_spawn..." or with extras
// {"meridian": "spawn"} marks where people start walking.
bool isSpawnNode(const tinygltf::Node& node) {
    if (node.name.rfind("meridian_spawn", 0) == 0) return true;
    if (!node.extras.IsObject() || !node.extras.Has("meridian")) return false;
    const tinygltf::Value& v = node.extras.Get("meridian");
    return v.IsString() && v.Get<std::string>() == "spawn";
}

class Loader {
  public:
    // Takes the model by reference and moves decoded images out of it (so their pixels are held
    // once, in the World).
    Loader(tinygltf::Model& model, std::string name) : m_(model), name_(std::move(name)) {}

    World load() {
        reportUnsupported();
        for (size_t v = 0; v < m_.bufferViews.size(); ++v) decodeMeshoptView(v);
        for (size_t i = 0; i < m_.materials.size(); ++i) world_.materials.push_back(material(i));
        loadScene();
        if (degenerate_ > 0)
            logWarn("{}: dropped {} degenerate (zero-area) triangle{}", name_, degenerate_,
                    degenerate_ == 1 ? "" : "s");
        if (world_.triangleCount() == 0) {
            if (skippedPrimitives_ > 0)
                fail("{}: no triangles: {} primitive{} skipped because their mode is not "
                     "TRIANGLES",
                     name_, skippedPrimitives_, skippedPrimitives_ == 1 ? "" : "s");
            fail("{}: no triangles: the scene has no meshes", name_);
        }
        world_.identity.kind = "gltf";
        return std::move(world_);
    }

  private:
    tinygltf::Model& m_;
    std::string name_;
    World world_;
    std::set<std::string> warned_;
    std::map<int, std::vector<uint32_t>>
        meshCache_; // glTF mesh -> World meshes (one per primitive)
    // Textures are shared per image, not per glTF texture entry: a file may have hundreds of
    // entries over a few dozen images (samplers are not kept: Meridian always samples linear,
    // mipmapped, repeat). One World texture per (image, colour space).
    std::map<std::pair<int, bool>, int> textureCache_; // (glTF image, sRGB) -> World texture
    std::map<int, int> imageTexture_; // glTF image -> the first World texture with its pixels
    int defaultMaterial_ = -1;
    size_t degenerate_ = 0;
    size_t skippedPrimitives_ = 0;

    void warnOnce(const std::string& key, const std::string& message) {
        if (warned_.insert(key).second) logWarn("{}: {}", name_, message);
    }

    void reportUnsupported() {
        for (const std::string& ext : m_.extensionsRequired)
            if (!kSupportedExtensions.count(ext))
                warnOnce("ext:" + ext, fmt::format("required extension {} is not supported; "
                                                   "loading the geometry that is usable",
                                                   ext));
        for (const std::string& ext : m_.extensionsUsed)
            if (!kSupportedExtensions.count(ext))
                warnOnce("ext:" + ext, fmt::format("extension {} is not supported (ignored)", ext));
        if (!m_.animations.empty())
            warnOnce("animations", fmt::format("animations are not supported ({} ignored; the "
                                               "static pose is loaded)",
                                               m_.animations.size()));
        if (!m_.skins.empty())
            warnOnce("skins", fmt::format("skins are not supported ({} ignored; meshes are "
                                          "loaded unskinned)",
                                          m_.skins.size()));
        if (!m_.cameras.empty())
            warnOnce("cameras",
                     fmt::format("cameras are not supported ({} ignored)", m_.cameras.size()));
    }

    // EXT_meshopt_compression (the extension's README): the view's bytes are stored compressed in
    // another buffer (`buffer`, `byteOffset`, `byteLength`) as `count` elements of `byteStride`
    // bytes; Debian's libmeshoptimizer decodes them into the view's own buffer (a fallback buffer
    // without data was given zeros before tinygltf parsed the file: prepareForTinygltf), then the
    // filter, if any, is undone in place.
    void decodeMeshoptView(size_t index) {
        tinygltf::BufferView& view = m_.bufferViews[index];
        auto it = view.extensions.find("EXT_meshopt_compression");
        if (it == view.extensions.end()) return;
        const std::string what = fmt::format("bufferView {} EXT_meshopt_compression", index);
        const tinygltf::Value& e = it->second;
        auto integer = [&](const char* key, bool required) -> size_t {
            const tinygltf::Value& x = e.Get(key);
            if (!x.IsNumber()) {
                if (required) fail("{}: {}: no {}", name_, what, key);
                return 0;
            }
            const double d = x.GetNumberAsDouble();
            if (!(d >= 0.0 && d <= 4294967295.0) || d != std::floor(d))
                fail("{}: {}: {} {} is not a non-negative integer", name_, what, key, d);
            return size_t(d);
        };
        auto text = [&](const char* key, const char* fallback) {
            const tinygltf::Value& x = e.Get(key);
            return x.IsString() ? x.Get<std::string>() : std::string(fallback);
        };
        const size_t buffer = integer("buffer", true), offset = integer("byteOffset", false);
        const size_t length = integer("byteLength", true), stride = integer("byteStride", true);
        const size_t count = integer("count", true);
        const std::string mode = text("mode", ""), filter = text("filter", "NONE");
        if (buffer >= m_.buffers.size())
            fail("{}: {}: buffer {} does not exist ({} buffers)", name_, what, buffer,
                 m_.buffers.size());
        const std::vector<unsigned char>& src = m_.buffers[buffer].data;
        if (offset > src.size() || length > src.size() - offset)
            fail("{}: {}: {} bytes from offset {} run past the end of buffer {} ({} bytes)", name_,
                 what, length, offset, buffer, src.size());
        if (view.buffer < 0 || size_t(view.buffer) >= m_.buffers.size())
            fail("{}: {}: the view's buffer {} does not exist", name_, what, view.buffer);
        std::vector<unsigned char>& dst = m_.buffers[size_t(view.buffer)].data;
        if (stride == 0 || stride > 256 || count == 0 || count > (size_t(1) << 28) / stride ||
            view.byteOffset > dst.size() || count * stride > dst.size() - view.byteOffset ||
            count * stride > view.byteLength)
            fail("{}: {}: {} elements of {} bytes do not fit the view ({} bytes)", name_, what,
                 count, stride, view.byteLength);
        unsigned char* out = dst.data() + view.byteOffset;
        const unsigned char* in = src.data() + offset;
        const bool indexStride = stride == 2 || stride == 4;
        int rc = 0;
        if (mode == "ATTRIBUTES" && stride % 4 == 0)
            rc = meshopt_decodeVertexBuffer(out, count, stride, in, length);
        else if (mode == "TRIANGLES" && indexStride && count % 3 == 0)
            rc = meshopt_decodeIndexBuffer(out, count, stride, in, length);
        else if (mode == "INDICES" && indexStride)
            rc = meshopt_decodeIndexSequence(out, count, stride, in, length);
        else
            fail("{}: {}: mode '{}' with byteStride {} and count {} is not one the extension "
                 "allows",
                 name_, what, mode, stride, count);
        if (rc != 0)
            fail("{}: {}: the compressed data does not decode (meshoptimizer error {})", name_,
                 what, rc);
        if (filter == "OCTAHEDRAL" && mode == "ATTRIBUTES" && (stride == 4 || stride == 8))
            meshopt_decodeFilterOct(out, count, stride);
        else if (filter == "QUATERNION" && mode == "ATTRIBUTES" && stride == 8)
            meshopt_decodeFilterQuat(out, count, stride);
        else if (filter == "EXPONENTIAL" && mode == "ATTRIBUTES")
            meshopt_decodeFilterExp(out, count, stride);
        else if (filter != "NONE")
            fail("{}: {}: filter '{}' does not go with mode {} and byteStride {}", name_, what,
                 filter, mode, stride);
    }

    // ---- accessors -------------------------------------------------------------------------

    // Bounds-checks `count` elements of `elemSize` bytes, `stride` apart, starting `offset` bytes
    // into buffer view `viewIndex`; returns a pointer to the first element.
    const uint8_t* viewData(int viewIndex, size_t offset, size_t count, size_t elemSize,
                            size_t stride, const std::string& what) const {
        if (viewIndex < 0 || size_t(viewIndex) >= m_.bufferViews.size())
            fail("{}: {}: bufferView {} does not exist ({} bufferViews)", name_, what, viewIndex,
                 m_.bufferViews.size());
        const tinygltf::BufferView& view = m_.bufferViews[viewIndex];
        if (view.buffer < 0 || size_t(view.buffer) >= m_.buffers.size())
            fail("{}: {}: bufferView {} refers to buffer {}, which does not exist ({} buffers)",
                 name_, what, viewIndex, view.buffer, m_.buffers.size());
        const std::vector<unsigned char>& data = m_.buffers[view.buffer].data;
        if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
            fail("{}: {}: bufferView {} (offset {}, length {}) runs past the end of buffer {} "
                 "({} bytes)",
                 name_, what, viewIndex, view.byteOffset, view.byteLength, view.buffer,
                 data.size());
        if (count == 0) return data.data() + view.byteOffset;
        const size_t avail = offset <= view.byteLength ? view.byteLength - offset : 0;
        if (offset > view.byteLength || avail < elemSize || (avail - elemSize) / stride < count - 1)
            fail("{}: {}: {} elements of {} bytes (stride {}) from offset {} run past the end of "
                 "bufferView {} ({} bytes)",
                 name_, what, count, elemSize, stride, offset, viewIndex, view.byteLength);
        return data.data() + view.byteOffset + offset;
    }

    // Reads accessor `index` as doubles (count * components), after checking its type against
    // `types` and every byte it touches against its buffer view and buffer. Sparse accessors are
    // applied (glTF 2.0, 3.6.2.3).
    std::vector<double> readAccessor(int index, std::initializer_list<int> types,
                                     const std::string& where, size_t& components,
                                     bool indices = false) const {
        if (index < 0 || size_t(index) >= m_.accessors.size())
            fail("{}: {}: accessor {} does not exist ({} accessors)", name_, where, index,
                 m_.accessors.size());
        const tinygltf::Accessor& a = m_.accessors[index];
        const std::string what = fmt::format("{}: accessor {}", where, index);
        bool typeOk = false;
        for (int t : types) typeOk = typeOk || t == a.type;
        components = componentCount(a.type);
        if (!typeOk || components == 0)
            fail("{}: {}: type {} is not what this attribute needs", name_, what, a.type);
        const size_t csize = componentSize(a.componentType);
        if (csize == 0) fail("{}: {}: invalid componentType {}", name_, what, a.componentType);
        if (indices) {
            if (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
                fail("{}: {}: indices must be unsigned byte, short or int, not componentType {}",
                     name_, what, a.componentType);
            if (a.normalized) fail("{}: {}: indices must not be normalized", name_, what);
        } else if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
            fail("{}: {}: unsigned int is only allowed for indices", name_, what);
        }
        if (a.normalized && a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT)
            fail("{}: {}: a float accessor cannot be normalized", name_, what);
        if (a.count == 0) fail("{}: {}: count is 0", name_, what);

        const size_t elemSize = components * csize;
        std::vector<double> out;
        if (a.bufferView >= 0) {
            const tinygltf::BufferView& view = size_t(a.bufferView) < m_.bufferViews.size()
                                                   ? m_.bufferViews[a.bufferView]
                                                   : tinygltf::BufferView();
            if (view.byteStride != 0 && view.byteStride < elemSize)
                fail("{}: {}: byteStride {} of bufferView {} is smaller than an element ({} "
                     "bytes)",
                     name_, what, view.byteStride, a.bufferView, elemSize);
            const size_t stride = view.byteStride ? view.byteStride : elemSize;
            const uint8_t* base =
                viewData(a.bufferView, a.byteOffset, a.count, elemSize, stride, what);
            out.resize(a.count * components);
            for (size_t i = 0; i < a.count; ++i)
                for (size_t c = 0; c < components; ++c)
                    out[i * components + c] =
                        readComponent(base + i * stride + c * csize, a.componentType, a.normalized);
        } else {
            // No buffer view: all zeros (then the sparse values, if any).
            if (a.count > kMaxZeroAccessorElements)
                fail("{}: {}: count {} without a bufferView exceeds the limit of {}", name_, what,
                     a.count, kMaxZeroAccessorElements);
            out.assign(a.count * components, 0.0);
        }

        if (a.sparse.isSparse) {
            const auto& sp = a.sparse;
            if (sp.count <= 0 || size_t(sp.count) > a.count)
                fail("{}: {}: sparse count {} is not in [1, {}]", name_, what, sp.count, a.count);
            const size_t isize = componentSize(sp.indices.componentType);
            if (sp.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                sp.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                sp.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
                fail("{}: {}: invalid sparse index componentType {}", name_, what,
                     sp.indices.componentType);
            if (sp.indices.byteOffset < 0 || sp.values.byteOffset < 0)
                fail("{}: {}: negative sparse byteOffset", name_, what);
            const size_t n = size_t(sp.count);
            const uint8_t* idx = viewData(sp.indices.bufferView, size_t(sp.indices.byteOffset), n,
                                          isize, isize, what + " sparse indices");
            const uint8_t* val = viewData(sp.values.bufferView, size_t(sp.values.byteOffset), n,
                                          elemSize, elemSize, what + " sparse values");
            for (size_t i = 0; i < n; ++i) {
                const double target =
                    readComponent(idx + i * isize, sp.indices.componentType, false);
                if (target >= double(a.count))
                    fail("{}: {}: sparse index {} beyond count {}", name_, what, target, a.count);
                const size_t t = size_t(target);
                for (size_t c = 0; c < components; ++c)
                    out[t * components + c] = readComponent(val + i * elemSize + c * csize,
                                                            a.componentType, a.normalized);
            }
        }
        return out;
    }

    template <typename V, size_t N>
    std::vector<V> readVectors(int index, int type, const std::string& where,
                               const char* attribute) const {
        size_t components = 0;
        std::vector<double> raw = readAccessor(index, {type}, where + " " + attribute, components);
        std::vector<V> out(raw.size() / N);
        for (size_t i = 0; i < out.size(); ++i) {
            for (size_t c = 0; c < N; ++c) {
                const double v = raw[i * N + c];
                if (!std::isfinite(v) || std::fabs(v) > double(std::numeric_limits<float>::max()))
                    fail("{}: {}: {} of vertex {} is not finite ({})", name_, where, attribute, i,
                         v);
                out[i][int(c)] = float(v);
            }
        }
        return out;
    }

    // ---- meshes ----------------------------------------------------------------------------

    uint32_t defaultMaterial() {
        if (defaultMaterial_ < 0) {
            // The glTF 2.0 default material (3.9.6): white, fully metallic and rough.
            Material mat;
            mat.name = "default";
            mat.baseColor = vec4(1.0f);
            mat.metallic = 1.0f;
            mat.roughness = 1.0f;
            defaultMaterial_ = int(world_.materials.size());
            world_.materials.push_back(mat);
        }
        return uint32_t(defaultMaterial_);
    }

    const std::vector<uint32_t>& mesh(int meshIndex) {
        auto found = meshCache_.find(meshIndex);
        if (found != meshCache_.end()) return found->second;
        const tinygltf::Mesh& gm = m_.meshes[meshIndex];
        std::vector<uint32_t> out;
        size_t triangles = 0, dropped = 0;
        for (size_t p = 0; p < gm.primitives.size(); ++p) {
            const std::string where = fmt::format("mesh {} primitive {}", meshIndex, p);
            Mesh mesh;
            size_t primTriangles = 0, primDropped = 0;
            if (!primitive(gm.primitives[p], where, mesh, primTriangles, primDropped)) continue;
            triangles += primTriangles;
            dropped += primDropped;
            if (mesh.indices.empty()) continue;
            mesh.name = gm.primitives.size() > 1 ? fmt::format("{}#{}", gm.name, p) : gm.name;
            out.push_back(uint32_t(world_.meshes.size()));
            world_.meshes.push_back(std::move(mesh));
        }
        if (triangles > 0 && dropped == triangles)
            fail("{}: mesh {}: all {} triangles are degenerate (zero area)", name_, meshIndex,
                 triangles);
        degenerate_ += dropped;
        return meshCache_.emplace(meshIndex, std::move(out)).first->second;
    }

    // One primitive's vertex streams and triangle list as read from the file (glTF axes until
    // toMeridian is applied).
    struct PrimitiveData {
        std::vector<vec3> positions, normals;
        std::vector<vec4> tangents;
        std::vector<vec2> uvs;
        std::vector<uint32_t> indices;
    };

    // Converts one primitive into `mesh`; false when it is skipped (not triangles).
    bool primitive(const tinygltf::Primitive& prim, const std::string& where, Mesh& mesh,
                   size_t& triangles, size_t& dropped) {
        if (!triangleMode(prim)) return false;
        PrimitiveData d = readPrimitive(prim, where);
        // Meridian axes for every direction read (positions, normals, tangents).
        for (vec3& p : d.positions) p = toMeridian(p);
        for (vec3& n : d.normals) n = toMeridian(n);
        for (vec4& t : d.tangents) t = vec4(toMeridian(vec3(t)), t.w);
        std::vector<vec3> faceNormals; // per kept triangle, area-weighted (|n| = 2 * area)
        triangles = d.indices.size() / 3;
        const std::vector<uint32_t> kept = keepTriangles(d, faceNormals, dropped);
        buildVertices(std::move(d), kept, faceNormals, where, mesh);
        finishTangents(mesh, where);
        if (prim.material >= 0) {
            if (size_t(prim.material) >= m_.materials.size())
                fail("{}: {}: material {} does not exist ({} materials)", name_, where,
                     prim.material, m_.materials.size());
            mesh.material = uint32_t(prim.material);
        } else {
            mesh.material = defaultMaterial();
        }
        return true;
    }

    // Whether the primitive is TRIANGLES (else one warning per mode and it is skipped); warns
    // once about what is ignored (morph targets, other attributes).
    bool triangleMode(const tinygltf::Primitive& prim) {
        const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        if (mode != TINYGLTF_MODE_TRIANGLES) {
            static const char* names[] = {"POINTS",      "LINES",     "LINE_LOOP",
                                          "LINE_STRIP",  "TRIANGLES", "TRIANGLE_STRIP",
                                          "TRIANGLE_FAN"};
            const std::string modeName = mode >= 0 && mode <= 6 ? names[mode] : "invalid";
            warnOnce(fmt::format("mode:{}", mode),
                     fmt::format("primitive mode {} ({}) is not supported: only TRIANGLES; such "
                                 "primitives are skipped",
                                 mode, modeName));
            ++skippedPrimitives_;
            return false;
        }
        if (!prim.targets.empty())
            warnOnce("morph", "morph targets are not supported (the base shape is loaded)");
        for (const auto& [attr, accessor] : prim.attributes) {
            (void)accessor;
            if (attr == "POSITION" || attr == "NORMAL" || attr == "TANGENT" || attr == "TEXCOORD_0")
                continue;
            if (attr.rfind("TEXCOORD_", 0) == 0)
                warnOnce("attr:" + attr, fmt::format("vertex attribute {} is not supported: only "
                                                     "TEXCOORD_0 (ignored)",
                                                     attr));
            else
                warnOnce("attr:" + attr,
                         fmt::format("vertex attribute {} is not supported (ignored)", attr));
        }
        return true;
    }

    // KHR_texture_transform, baked into this primitive's UVs (one material per mesh), before
    // tangents are generated from them.
    void transformUvs(const tinygltf::Primitive& prim, std::vector<vec2>& uvs) {
        if (uvs.empty() || prim.material < 0 || size_t(prim.material) >= m_.materials.size())
            return;
        const mat3 t = materialUvTransform(size_t(prim.material));
        if (t != mat3(1.0f))
            for (vec2& uv : uvs) uv = vec2(t * vec3(uv, 1.0f));
    }

    // A KHR_draco_mesh_compression primitive (the extension's README): the Draco bitstream in
    // `bufferView`, decoded by Debian's libdraco; `attributes` maps each glTF attribute to the
    // Draco attribute's unique id. The points come in Draco's order (the accessors describe the
    // decoded data and hold none), the triangles are Draco's faces.
    PrimitiveData readDracoPrimitive(const tinygltf::Primitive& prim, const tinygltf::Value& ext,
                                     const std::string& where) {
        const std::string what = where + " KHR_draco_mesh_compression";
        const tinygltf::Value& viewValue = ext.Get("bufferView");
        const tinygltf::Value& ids = ext.Get("attributes");
        if (!viewValue.IsInt() || !ids.IsObject())
            fail("{}: {}: needs an integer bufferView and an attributes object", name_, what);
        const int view = viewValue.GetNumberAsInt();
        const size_t length = size_t(view) < m_.bufferViews.size() && view >= 0
                                  ? m_.bufferViews[size_t(view)].byteLength
                                  : 0;
        const uint8_t* bytes =
            viewData(view, 0, 1, std::max<size_t>(length, 1), std::max<size_t>(length, 1), what);
        draco::DecoderBuffer buffer;
        buffer.Init(reinterpret_cast<const char*>(bytes), length);
        draco::Decoder decoder;
        auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
        if (!decoded.ok())
            fail("{}: {}: the Draco data of bufferView {} does not decode: {}", name_, what, view,
                 decoded.status().error_msg_string());
        const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
        PrimitiveData d;
        const size_t points = mesh->num_points();
        auto read = [&](const char* name, int components, float* out, size_t stride) {
            const tinygltf::Value& id = ids.Get(name);
            if (!id.IsInt()) return false;
            const draco::PointAttribute* a =
                mesh->GetAttributeByUniqueId(uint32_t(id.GetNumberAsInt()));
            if (!a)
                fail("{}: {}: attribute {} names Draco attribute {}, which the data lacks", name_,
                     what, name, id.GetNumberAsInt());
            if (a->num_components() != components)
                fail("{}: {}: Draco attribute {} has {} components, {} needs {}", name_, what,
                     id.GetNumberAsInt(), int(a->num_components()), name, components);
            for (size_t i = 0; i < points; ++i)
                if (!a->ConvertValue<float>(a->mapped_index(draco::PointIndex(uint32_t(i))),
                                            int8_t(components), out + i * stride))
                    fail("{}: {}: Draco attribute {} does not convert to float", name_, what, name);
            return true;
        };
        d.positions.resize(points);
        if (!read("POSITION", 3, &d.positions.data()->x, 3))
            fail("{}: {}: no POSITION among the compressed attributes", name_, what);
        d.normals.resize(points);
        if (!read("NORMAL", 3, &d.normals.data()->x, 3)) d.normals.clear();
        d.tangents.resize(points);
        if (!read("TANGENT", 4, &d.tangents.data()->x, 4)) d.tangents.clear();
        d.uvs.resize(points);
        if (!read("TEXCOORD_0", 2, &d.uvs.data()->x, 2)) d.uvs.clear();
        transformUvs(prim, d.uvs);
        d.indices.reserve(size_t(mesh->num_faces()) * 3);
        for (uint32_t f = 0; f < mesh->num_faces(); ++f)
            for (const draco::PointIndex& p : mesh->face(draco::FaceIndex(f)))
                d.indices.push_back(p.value());
        for (const uint32_t i : d.indices)
            if (i >= points)
                fail("{}: {}: a face refers to point {} of {}", name_, what, i, points);
        return d;
    }

    // The primitive's attributes and indices, validated against each other.
    PrimitiveData readPrimitive(const tinygltf::Primitive& prim, const std::string& where) {
        if (auto ext = prim.extensions.find("KHR_draco_mesh_compression");
            ext != prim.extensions.end())
            return readDracoPrimitive(prim, ext->second, where);
        auto attribute = [&](const char* name) {
            auto it = prim.attributes.find(name);
            return it == prim.attributes.end() ? -1 : it->second;
        };
        const int posAcc = attribute("POSITION");
        if (posAcc < 0) fail("{}: {}: no POSITION attribute", name_, where);
        PrimitiveData d;
        d.positions = readVectors<vec3, 3>(posAcc, TINYGLTF_TYPE_VEC3, where, "POSITION");
        const size_t vertexCount = d.positions.size();
        if (vertexCount > std::numeric_limits<uint32_t>::max())
            fail("{}: {}: {} vertices is more than 32-bit indices address", name_, where,
                 vertexCount);
        auto checkCount = [&](size_t count, const char* attr) {
            if (count != vertexCount)
                fail("{}: {}: {} has {} elements but POSITION has {}", name_, where, attr, count,
                     vertexCount);
        };
        if (int acc = attribute("NORMAL"); acc >= 0) {
            d.normals = readVectors<vec3, 3>(acc, TINYGLTF_TYPE_VEC3, where, "NORMAL");
            checkCount(d.normals.size(), "NORMAL");
        }
        if (int acc = attribute("TANGENT"); acc >= 0) {
            d.tangents = readVectors<vec4, 4>(acc, TINYGLTF_TYPE_VEC4, where, "TANGENT");
            checkCount(d.tangents.size(), "TANGENT");
        }
        if (int acc = attribute("TEXCOORD_0"); acc >= 0) {
            d.uvs = readVectors<vec2, 2>(acc, TINYGLTF_TYPE_VEC2, where, "TEXCOORD_0");
            checkCount(d.uvs.size(), "TEXCOORD_0");
        }
        transformUvs(prim, d.uvs);

        std::vector<uint32_t>& indices = d.indices;
        if (prim.indices >= 0) {
            size_t components = 0;
            std::vector<double> raw = readAccessor(prim.indices, {TINYGLTF_TYPE_SCALAR},
                                                   where + " indices", components, true);
            indices.resize(raw.size());
            for (size_t i = 0; i < raw.size(); ++i) {
                if (raw[i] >= double(vertexCount))
                    fail("{}: {}: index {} beyond vertex count {}", name_, where, raw[i],
                         vertexCount);
                indices[i] = uint32_t(raw[i]);
            }
        } else {
            indices.resize(vertexCount);
            for (size_t i = 0; i < vertexCount; ++i) indices[i] = uint32_t(i);
        }
        if (indices.size() % 3 != 0)
            fail("{}: {}: {} {} is not a multiple of 3 (TRIANGLES)", name_, where, indices.size(),
                 prim.indices >= 0 ? "indices" : "vertices");
        return d;
    }

    // The triangles with a non-zero area (their area-weighted normals in `faceNormals`); the
    // others are counted in `dropped`.
    static std::vector<uint32_t> keepTriangles(const PrimitiveData& d,
                                               std::vector<vec3>& faceNormals, size_t& dropped) {
        const std::vector<vec3>& positions = d.positions;
        const std::vector<uint32_t>& indices = d.indices;
        std::vector<uint32_t> kept;
        kept.reserve(indices.size());
        for (size_t t = 0; t < indices.size(); t += 3) {
            const uint32_t a = indices[t], b = indices[t + 1], c = indices[t + 2];
            const vec3 n = glm::cross(positions[b] - positions[a], positions[c] - positions[a]);
            const float len = glm::length(n);
            if (!(len > 0.0f) || !std::isfinite(len)) {
                ++dropped;
                continue;
            }
            kept.insert(kept.end(), {a, b, c});
            faceNormals.push_back(n);
        }
        return kept;
    }

    // The mesh's vertices: flat-shaded corners without normals, else the file's vertices with
    // zero-length normals repaired.
    void buildVertices(PrimitiveData d, const std::vector<uint32_t>& kept,
                       const std::vector<vec3>& faceNormals, const std::string& where, Mesh& mesh) {
        std::vector<vec3>& positions = d.positions;
        std::vector<vec3>& normals = d.normals;
        std::vector<vec4>& tangents = d.tangents;
        std::vector<vec2>& uvs = d.uvs;
        const size_t vertexCount = positions.size();
        if (normals.empty()) {
            // glTF 2.0 (3.7.2.1): without normals, flat normals. Every kept corner becomes its
            // own vertex with its triangle's normal.
            for (size_t t = 0; t < kept.size(); t += 3) {
                const vec3 n = glm::normalize(faceNormals[t / 3]);
                for (size_t k = 0; k < 3; ++k) {
                    const uint32_t v = kept[t + k];
                    mesh.positions.push_back(positions[v]);
                    mesh.normals.push_back(n);
                    if (!tangents.empty()) mesh.tangents.push_back(tangents[v]);
                    mesh.uvs.push_back(uvs.empty() ? vec2(0.0f) : uvs[v]);
                    mesh.indices.push_back(uint32_t(mesh.indices.size()));
                }
            }
        } else {
            // Zero-length normals in the file (seen in the wild) take the area-weighted normal of
            // the triangles around the vertex.
            std::vector<vec3> accumulated(vertexCount, vec3(0.0f));
            for (size_t t = 0; t < kept.size(); t += 3)
                for (size_t k = 0; k < 3; ++k) accumulated[kept[t + k]] += faceNormals[t / 3];
            size_t repaired = 0;
            for (size_t v = 0; v < vertexCount; ++v) {
                const float len = glm::length(normals[v]);
                if (len > 1e-20f) {
                    normals[v] /= len;
                } else {
                    const float alen = glm::length(accumulated[v]);
                    normals[v] =
                        alen > 0.0f && std::isfinite(alen) ? accumulated[v] / alen : vec3(0, 0, 1);
                    ++repaired;
                }
            }
            if (repaired > 0)
                warnOnce("zero-normal", fmt::format("{}: {} zero-length normals replaced by the "
                                                    "surface normal",
                                                    where, repaired));
            mesh.positions = std::move(positions);
            mesh.normals = std::move(normals);
            mesh.tangents = std::move(tangents);
            mesh.uvs = uvs.empty() ? std::vector<vec2>(vertexCount, vec2(0.0f)) : std::move(uvs);
            mesh.indices = kept;
        }
    }

    // Generated tangents when the file has none; zero-length ones regenerated.
    void finishTangents(Mesh& mesh, const std::string& where) {
        if (mesh.tangents.empty()) {
            mesh.tangents = generateTangents(mesh);
        } else {
            size_t repaired = 0;
            std::vector<vec4> generated;
            for (size_t v = 0; v < mesh.tangents.size(); ++v) {
                vec3 t = vec3(mesh.tangents[v]);
                const float len = glm::length(t);
                if (len > 1e-20f) {
                    mesh.tangents[v] = vec4(t / len, mesh.tangents[v].w < 0.0f ? -1.0f : 1.0f);
                } else {
                    if (generated.empty()) generated = generateTangents(mesh);
                    mesh.tangents[v] = generated[v];
                    ++repaired;
                }
            }
            if (repaired > 0)
                warnOnce("zero-tangent",
                         fmt::format("{}: {} zero-length tangents regenerated", where, repaired));
        }
    }

    // ---- materials and textures ------------------------------------------------------------

    // KHR_texture_transform of one texture reference: uv' = T * R * S * (u, v, 1) with T the
    // offset, R the rotation by r (the specification's GLSL mat3(cos r, sin r, 0, -sin r, cos r,
    // 0, 0, 0, 1), column-major) and S the scale (the extension's README, "Overview"). Identity
    // without the extension.
    mat3 uvTransform(const tinygltf::ExtensionMap& extensions, const std::string& where) {
        auto it = extensions.find("KHR_texture_transform");
        if (it == extensions.end() || !it->second.IsObject()) return mat3(1.0f);
        const tinygltf::Value& ext = it->second;
        auto number = [&](const tinygltf::Value& v, const char* what) {
            const double d = v.IsNumber() ? v.GetNumberAsDouble() : NAN;
            if (!std::isfinite(d) || std::fabs(d) > 1e6)
                fail("{}: {}: KHR_texture_transform {} is not a finite number", name_, where, what);
            return float(d);
        };
        auto pair = [&](const char* key, vec2 fallback) {
            if (!ext.Has(key)) return fallback;
            const tinygltf::Value& v = ext.Get(key);
            if (!v.IsArray() || v.ArrayLen() != 2)
                fail("{}: {}: KHR_texture_transform {} is not two numbers", name_, where, key);
            return vec2(number(v.Get(0), key), number(v.Get(1), key));
        };
        const vec2 offset = pair("offset", vec2(0.0f));
        const vec2 scale = pair("scale", vec2(1.0f));
        const float r = ext.Has("rotation") ? number(ext.Get("rotation"), "rotation") : 0.0f;
        if (ext.Has("texCoord"))
            warnOnce("ext:KHR_texture_transform:texCoord",
                     "KHR_texture_transform texCoord is not supported (TEXCOORD_0 is used)");
        // Column-major: columns are the images of (1,0,0), (0,1,0), (0,0,1).
        const mat3 translation(vec3(1, 0, 0), vec3(0, 1, 0), vec3(offset, 1));
        const mat3 rotation(vec3(std::cos(r), std::sin(r), 0), vec3(-std::sin(r), std::cos(r), 0),
                            vec3(0, 0, 1));
        const mat3 scaling(vec3(scale.x, 0, 0), vec3(0, scale.y, 0), vec3(0, 0, 1));
        return translation * rotation * scaling;
    }

    // The UV transform of a material: its base colour texture's (else its normal texture's).
    // Meridian has one UV set per mesh, so other textures of the material with a different
    // transform use this one too (warned once).
    mat3 materialUvTransform(size_t index) {
        const tinygltf::Material& gm = m_.materials[index];
        const std::string where = fmt::format("material {}", index);
        const auto& base = gm.pbrMetallicRoughness.baseColorTexture;
        const mat3 t = base.index >= 0
                           ? uvTransform(base.extensions, where + " baseColorTexture")
                           : uvTransform(gm.normalTexture.extensions, where + " normalTexture");
        for (const tinygltf::ExtensionMap* e :
             {&gm.normalTexture.extensions, &gm.emissiveTexture.extensions,
              &gm.pbrMetallicRoughness.metallicRoughnessTexture.extensions}) {
            const bool used = e == &gm.normalTexture.extensions ? gm.normalTexture.index >= 0
                              : e == &gm.emissiveTexture.extensions
                                  ? gm.emissiveTexture.index >= 0
                                  : gm.pbrMetallicRoughness.metallicRoughnessTexture.index >= 0;
            if (used && uvTransform(*e, where) != t)
                warnOnce("ext:KHR_texture_transform:differs",
                         "KHR_texture_transform differs between the textures of a material: the "
                         "base colour's transform is used for all of them");
        }
        return t;
    }

    Material material(size_t index) {
        const tinygltf::Material& gm = m_.materials[index];
        const std::string where = fmt::format("material {}", index);
        Material mat;
        mat.name = gm.name;
        const auto& pbr = gm.pbrMetallicRoughness;
        if (pbr.baseColorFactor.size() != 4)
            fail("{}: {}: baseColorFactor has {} values, not 4", name_, where,
                 pbr.baseColorFactor.size());
        for (int c = 0; c < 4; ++c) {
            const double v = pbr.baseColorFactor[c];
            if (!std::isfinite(v)) fail("{}: {}: baseColorFactor is not finite", name_, where);
            mat.baseColor[c] = float(std::clamp(v, 0.0, 1.0));
        }
        if (!std::isfinite(pbr.metallicFactor) || !std::isfinite(pbr.roughnessFactor))
            fail("{}: {}: metallicFactor or roughnessFactor is not finite", name_, where);
        mat.metallic = float(std::clamp(pbr.metallicFactor, 0.0, 1.0));
        mat.roughness = float(std::clamp(pbr.roughnessFactor, 0.0, 1.0));
        if (!gm.emissiveFactor.empty()) {
            if (gm.emissiveFactor.size() != 3)
                fail("{}: {}: emissiveFactor has {} values, not 3", name_, where,
                     gm.emissiveFactor.size());
            for (int c = 0; c < 3; ++c) {
                const double v = gm.emissiveFactor[c];
                if (!std::isfinite(v)) fail("{}: {}: emissiveFactor is not finite", name_, where);
                mat.emissive[c] = float(std::clamp(v, 0.0, 1.0));
            }
        }
        if (auto it = gm.extensions.find("KHR_materials_emissive_strength");
            it != gm.extensions.end()) {
            const tinygltf::Value& ext = it->second;
            if (ext.IsObject() && ext.Has("emissiveStrength")) {
                const tinygltf::Value& s = ext.Get("emissiveStrength");
                const double v = s.IsNumber() ? s.GetNumberAsDouble() : -1.0;
                if (!std::isfinite(v) || v < 0.0 || v > double(std::numeric_limits<float>::max()))
                    fail("{}: {}: KHR_materials_emissive_strength has an invalid emissiveStrength",
                         name_, where);
                mat.emissiveStrength = float(v);
            }
        }
        mat.doubleSided = gm.doubleSided;
        // Alpha cut-out (shaders/shared/alpha.h). glTF's alphaCutoff defaults to 0.5 and only
        // applies to MASK; BLEND (sorted transparency) is not rendered, so it is cut out at 0.5.
        if (gm.alphaMode == "MASK") {
            if (!std::isfinite(gm.alphaCutoff) || gm.alphaCutoff < 0.0)
                fail("{}: {}: alphaCutoff {} is not a number >= 0", name_, where, gm.alphaCutoff);
            mat.alphaCutoff = float(std::min(gm.alphaCutoff, 1.0));
        } else if (gm.alphaMode == "BLEND") {
            warnOnce("alpha:BLEND", "alphaMode BLEND is treated as MASK with alphaCutoff 0.5 "
                                    "(no sorted transparency)");
            mat.alphaCutoff = 0.5f;
        } else if (gm.alphaMode != "OPAQUE") {
            fail("{}: {}: alphaMode '{}' is not OPAQUE, MASK or BLEND", name_, where, gm.alphaMode);
        }
        if (gm.occlusionTexture.index >= 0)
            warnOnce("occlusion", "occlusionTexture is not supported (ignored: the probes and "
                                  "SSAO provide occlusion)");
        if (!std::isfinite(gm.normalTexture.scale))
            fail("{}: {}: normalTexture scale is not finite", name_, where);
        mat.normalScale = float(std::clamp(gm.normalTexture.scale, -1e6, 1e6));
        mat.baseColorTexture =
            texture(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                    pbr.baseColorTexture.extensions, true, where + " baseColorTexture");
        mat.metallicRoughnessTexture = texture(
            pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
            pbr.metallicRoughnessTexture.extensions, false, where + " metallicRoughnessTexture");
        mat.normalTexture = texture(gm.normalTexture.index, gm.normalTexture.texCoord,
                                    gm.normalTexture.extensions, false, where + " normalTexture");
        mat.emissiveTexture =
            texture(gm.emissiveTexture.index, gm.emissiveTexture.texCoord,
                    gm.emissiveTexture.extensions, true, where + " emissiveTexture");
        return mat;
    }

    // (The texture reference's extensions: KHR_texture_transform is baked into the mesh's UVs,
    // materialUvTransform.)
    int texture(int index, int texCoord, const tinygltf::ExtensionMap& /*extensions*/, bool srgb,
                const std::string& where) {
        if (index < 0) return -1;
        if (size_t(index) >= m_.textures.size())
            fail("{}: {}: texture {} does not exist ({} textures)", name_, where, index,
                 m_.textures.size());
        if (texCoord != 0) {
            warnOnce(fmt::format("texcoord:{}", texCoord),
                     fmt::format("textures on texCoord {} are not supported: only TEXCOORD_0 "
                                 "(such textures are ignored)",
                                 texCoord));
            return -1;
        }
        const tinygltf::Texture& gt = m_.textures[index];
        if (gt.source < 0) {
            warnOnce("nosource", "textures without a PNG or JPEG source (e.g. KHR_texture_basisu) "
                                 "are not supported (ignored)");
            return -1;
        }
        if (size_t(gt.source) >= m_.images.size())
            fail("{}: texture {}: image {} does not exist ({} images)", name_, index, gt.source,
                 m_.images.size());
        auto cached = textureCache_.find({gt.source, srgb});
        if (cached != textureCache_.end()) return cached->second;
        Texture tex;
        tex.name = !m_.images[gt.source].name.empty() ? m_.images[gt.source].name : gt.name;
        tex.srgb = srgb;
        if (auto first = imageTexture_.find(gt.source); first != imageTexture_.end()) {
            // The same image in the other colour space: a copy (the GPU needs both formats).
            const Texture& other = world_.textures[size_t(first->second)];
            tex.width = other.width;
            tex.height = other.height;
            tex.rgba = other.rgba;
        } else {
            uvec2 size;
            takeImage(gt.source, size, tex.rgba);
            tex.width = size.x;
            tex.height = size.y;
        }
        const int out = int(world_.textures.size());
        world_.textures.push_back(std::move(tex));
        textureCache_[{gt.source, srgb}] = out;
        imageTexture_.emplace(gt.source, out);
        return out;
    }

    // The decoded RGBA8 pixels of an image, moved out of the model (called once per image).
    void takeImage(int index, uvec2& size, std::vector<uint8_t>& rgba) {
        tinygltf::Image& gi = m_.images[index];
        if (!gi.image.empty()) {
            // Decoded by loadImageCallback.
            if (gi.width <= 0 || gi.height <= 0 || gi.component != 4 || gi.bits != 8 ||
                gi.image.size() != size_t(gi.width) * size_t(gi.height) * 4)
                fail("{}: image {}: decoded data does not match its size", name_, index);
            size = uvec2(uint32_t(gi.width), uint32_t(gi.height));
            rgba = std::move(gi.image);
            gi.image = {};
        } else if (gi.bufferView >= 0) {
            const std::string where = fmt::format("image {}", index);
            const size_t length = size_t(gi.bufferView) < m_.bufferViews.size()
                                      ? m_.bufferViews[gi.bufferView].byteLength
                                      : 0;
            const uint8_t* data =
                viewData(gi.bufferView, 0, 1, length, length == 0 ? 1 : length, where);
            int w = 0, h = 0;
            std::string why;
            if (!decodeRgba8(data, length, w, h, rgba, why)) fail("{}: {}: {}", name_, where, why);
            size = uvec2(uint32_t(w), uint32_t(h));
        } else if (!gi.uri.empty()) {
            // tinygltf keeps the URI of an external image it could not read and only warns.
            fail("{}: image {}: cannot load '{}' (missing file, or an external URI when loading "
                 "from memory)",
                 name_, index, gi.uri);
        } else {
            fail("{}: image {}: no image data", name_, index);
        }
    }

    // ---- nodes, lights, scene --------------------------------------------------------------

    mat4 localMatrix(int index) const {
        const tinygltf::Node& node = m_.nodes[index];
        mat4 local(1.0f);
        auto bad = [&](const char* what) { fail("{}: node {}: {}", name_, index, what); };
        for (const auto* v : {&node.matrix, &node.translation, &node.rotation, &node.scale})
            for (double x : *v)
                if (!std::isfinite(x) || std::fabs(x) > 1e30) bad("non-finite transform");
        if (!node.matrix.empty()) {
            if (node.matrix.size() != 16) bad("matrix does not have 16 values");
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) local[c][r] = float(node.matrix[c * 4 + r]);
            return local;
        }
        if (!node.translation.empty()) {
            if (node.translation.size() != 3) bad("translation does not have 3 values");
            local =
                glm::translate(local, vec3(float(node.translation[0]), float(node.translation[1]),
                                           float(node.translation[2])));
        }
        if (!node.rotation.empty()) {
            if (node.rotation.size() != 4) bad("rotation does not have 4 values");
            // glTF stores quaternions as (x, y, z, w).
            glm::quat q(float(node.rotation[3]), float(node.rotation[0]), float(node.rotation[1]),
                        float(node.rotation[2]));
            const float len = glm::length(q);
            if (!(len > 1e-6f)) bad("rotation quaternion has zero length");
            local = local * glm::mat4_cast(q / len);
        }
        if (!node.scale.empty()) {
            if (node.scale.size() != 3) bad("scale does not have 3 values");
            local = glm::scale(
                local, vec3(float(node.scale[0]), float(node.scale[1]), float(node.scale[2])));
        }
        return local;
    }

    void light(int nodeIndex, const tinygltf::Value& ext, const mat4& world) {
        const std::string where = fmt::format("node {}", nodeIndex);
        if (!ext.IsObject() || !ext.Has("light") || !ext.Get("light").IsNumber())
            fail("{}: {}: KHR_lights_punctual has no light index", name_, where);
        const double li = ext.Get("light").GetNumberAsDouble();
        if (!(li >= 0.0) || li >= double(m_.lights.size()) || li != std::floor(li))
            fail("{}: {}: light {} does not exist ({} lights)", name_, where, li, m_.lights.size());
        const tinygltf::Light& gl = m_.lights[size_t(li)];
        Light out;
        if (gl.type == "point") {
            out.type = Light::Type::Point;
        } else if (gl.type == "spot") {
            out.type = Light::Type::Spot;
        } else if (gl.type == "directional") {
            warnOnce("directional", "directional lights are not supported (ignored: the sun and "
                                    "moon are Meridian's directional lights)");
            return;
        } else {
            fail("{}: light {}: unknown type '{}'", name_, size_t(li), gl.type);
        }
        if (!gl.color.empty()) {
            if (gl.color.size() != 3)
                fail("{}: light {}: color has {} values, not 3", name_, size_t(li),
                     gl.color.size());
            for (int c = 0; c < 3; ++c) {
                if (!std::isfinite(gl.color[c]) || gl.color[c] < 0.0 || gl.color[c] > 1e30)
                    fail("{}: light {}: color is not finite and non-negative", name_, size_t(li));
                out.color[c] = float(gl.color[c]);
            }
        }
        if (!std::isfinite(gl.intensity) || gl.intensity < 0.0 || gl.intensity > 1e30)
            fail("{}: light {}: intensity is not finite and non-negative", name_, size_t(li));
        if (!std::isfinite(gl.range) || gl.range < 0.0 || gl.range > 1e30)
            fail("{}: light {}: range is not finite and non-negative", name_, size_t(li));
        out.intensity = float(gl.intensity);
        out.range = float(gl.range);
        if (out.type == Light::Type::Spot) {
            double inner = gl.spot.innerConeAngle, outer = gl.spot.outerConeAngle;
            if (!std::isfinite(inner) || !std::isfinite(outer))
                fail("{}: light {}: spot cone angles are not finite", name_, size_t(li));
            // KHR_lights_punctual: 0 <= inner < outer <= pi/2.
            const double clampedOuter = std::clamp(outer, 1e-4, kPi / 2.0);
            const double clampedInner = std::clamp(inner, 0.0, clampedOuter * 0.999);
            if (clampedOuter != outer || clampedInner != inner)
                warnOnce("cone", fmt::format("light {}: spot cone angles {} and {} clamped to 0 <= "
                                             "inner < outer <= pi/2",
                                             size_t(li), inner, outer));
            out.innerConeAngle = float(clampedInner);
            out.outerConeAngle = float(clampedOuter);
        }
        // The light sits at the node's origin and shines along the node's -Z (the extension's
        // convention), both taken to Meridian axes.
        const mat4 toWorld = kGltfToMeridian * world;
        out.position = vec3(toWorld * vec4(0, 0, 0, 1));
        vec3 dir = mat3(toWorld) * vec3(0, 0, -1);
        const float len = glm::length(dir);
        if (!(len > 1e-20f) || !finite(out.position))
            fail("{}: {}: the transform of the light is degenerate", name_, where);
        out.direction = dir / len;
        out.nightOnly = false; // a glTF light is on all day; lanterns are a town concept
        world_.lights.push_back(out);
    }

    void loadScene() {
        std::vector<int> roots;
        if (!m_.scenes.empty()) {
            int sceneIndex = m_.defaultScene < 0 ? 0 : m_.defaultScene;
            if (size_t(sceneIndex) >= m_.scenes.size())
                fail("{}: the default scene {} does not exist ({} scenes)", name_, sceneIndex,
                     m_.scenes.size());
            roots = m_.scenes[sceneIndex].nodes;
        } else {
            // No scene: every node that is no other node's child is a root.
            std::vector<char> isChild(m_.nodes.size(), 0);
            for (const tinygltf::Node& node : m_.nodes)
                for (int c : node.children)
                    if (c >= 0 && size_t(c) < m_.nodes.size()) isChild[c] = 1;
            for (size_t i = 0; i < m_.nodes.size(); ++i)
                if (!isChild[i]) roots.push_back(int(i));
            if (!m_.nodes.empty())
                warnOnce("noscene", "the file has no scene: every root node is loaded");
        }

        // Depth first with an explicit stack (deep hierarchies must not overflow the call stack).
        // glTF nodes form disjoint trees, so a node met twice is a cycle or has two parents.
        std::vector<char> visited(m_.nodes.size(), 0);
        std::vector<std::pair<int, mat4>> stack;
        for (auto it = roots.rbegin(); it != roots.rend(); ++it)
            stack.emplace_back(*it, mat4(1.0f));
        while (!stack.empty()) {
            auto [index, parent] = stack.back();
            stack.pop_back();
            if (index < 0 || size_t(index) >= m_.nodes.size())
                fail("{}: node {} does not exist ({} nodes)", name_, index, m_.nodes.size());
            if (visited[index])
                fail("{}: node {} appears twice in the scene (a cycle, or a node with two "
                     "parents)",
                     name_, index);
            visited[index] = 1;
            const tinygltf::Node& node = m_.nodes[index];
            const mat4 world = parent * localMatrix(index);
            if (node.skin >= 0)
                warnOnce("skins", "skins are not supported (meshes are loaded unskinned)");
            if (node.camera >= 0) warnOnce("cameras", "cameras are not supported (ignored)");
            if (node.mesh >= 0) {
                if (size_t(node.mesh) >= m_.meshes.size())
                    fail("{}: node {}: mesh {} does not exist ({} meshes)", name_, index, node.mesh,
                         m_.meshes.size());
                // Mesh data is stored in Meridian axes, so the glTF transform is conjugated.
                const mat4 transform = kGltfToMeridian * world * kMeridianToGltf;
                for (uint32_t meshIndex : mesh(node.mesh)) {
                    Instance inst;
                    inst.mesh = meshIndex;
                    inst.transform = transform;
                    world_.instances.push_back(inst);
                }
            }
            if (auto it = node.extensions.find("KHR_lights_punctual"); it != node.extensions.end())
                light(index, it->second, world);
            if (isSpawnNode(node)) {
                // The node's origin, in Meridian axes (docs/gltf.md, "Spawn points").
                SpawnPoint spawn;
                spawn.name = node.name.empty() ? fmt::format("node {}", index) : node.name;
                spawn.position = vec3(kGltfToMeridian * world * vec4(0.0f, 0.0f, 0.0f, 1.0f));
                world_.spawns.push_back(std::move(spawn));
            }
            for (auto c = node.children.rbegin(); c != node.children.rend(); ++c)
                stack.emplace_back(*c, world);
        }
    }
};

// When tinygltf rejects a file that requires an extension Meridian lacks (a Draco-compressed
// mesh has accessors without buffer views, for one), the extension is the real cause: name it.
std::string requiredExtensionsHint(std::span<const uint8_t> bytes, bool glb) {
    std::span<const uint8_t> json = bytes;
    if (glb) json = bytes.subspan(20, readU32(bytes.data() + 12)); // checked by checkGlb
    const nlohmann::json doc = nlohmann::json::parse(json.begin(), json.end(), nullptr, false);
    if (!doc.is_object() || !doc.contains("extensionsRequired") ||
        !doc["extensionsRequired"].is_array())
        return "";
    std::string missing;
    for (const nlohmann::json& ext : doc["extensionsRequired"])
        if (ext.is_string() && !kSupportedExtensions.count(ext.get<std::string>()))
            missing += (missing.empty() ? "" : ", ") + ext.get<std::string>();
    return missing.empty()
               ? ""
               : fmt::format(" (the file requires {}, which is not supported)", missing);
}

// tinygltf 2.7 insists that a primitive's index accessor has a buffer view, which a Draco
// primitive's does not (its indices are in the Draco data). The loader reads such a primitive's
// triangles from the Draco faces, so its `indices` are dropped from the JSON before tinygltf
// parses it (the GLB is re-assembled with the new JSON chunk). Files without the extension are
// passed on unchanged.
//
// EXT_meshopt_compression's fallback buffers hold no data (no `uri`, and in a GLB not the BIN
// chunk), which tinygltf refuses too: such a buffer gets a data URI of zeros of its byteLength,
// which decodeMeshoptView then fills.
std::vector<uint8_t> prepareForTinygltf(std::span<const uint8_t> bytes, bool glb) {
    std::span<const uint8_t> json = bytes;
    if (glb) json = bytes.subspan(20, readU32(bytes.data() + 12)); // checked by checkGlb
    static constexpr std::string_view kDraco = "KHR_draco_mesh_compression";
    static constexpr std::string_view kMeshopt = "EXT_meshopt_compression";
    const std::string_view text(reinterpret_cast<const char*>(json.data()), json.size());
    if (text.find(kDraco) == std::string_view::npos &&
        text.find(kMeshopt) == std::string_view::npos)
        return {};
    nlohmann::json doc = nlohmann::json::parse(json.begin(), json.end(), nullptr, false);
    if (!doc.is_object()) return {};
    if (doc.contains("buffers") && doc["buffers"].is_array())
        for (nlohmann::json& b : doc["buffers"])
            if (b.is_object() && !b.contains("uri") && b.contains("extensions") &&
                b["extensions"].is_object() && b["extensions"].contains(kMeshopt) &&
                b.contains("byteLength") && b["byteLength"].is_number_unsigned() &&
                b["byteLength"].get<uint64_t>() <= (uint64_t(1) << 30)) {
                const size_t n = b["byteLength"].get<size_t>();
                std::string uri = "data:application/octet-stream;base64,";
                uri.append((n + 2) / 3 * 4, 'A');
                if (n % 3 != 0) uri.replace(uri.size() - (3 - n % 3), 3 - n % 3, 3 - n % 3, '=');
                b["uri"] = std::move(uri);
            }
    if (doc.contains("meshes") && doc["meshes"].is_array())
        for (nlohmann::json& mesh : doc["meshes"])
            if (mesh.is_object() && mesh.contains("primitives") && mesh["primitives"].is_array())
                for (nlohmann::json& prim : mesh["primitives"])
                    if (prim.is_object() && prim.contains("extensions") &&
                        prim["extensions"].is_object() && prim["extensions"].contains(kDraco))
                        prim.erase("indices");
    std::string out = doc.dump();
    if (!glb) return std::vector<uint8_t>(out.begin(), out.end());
    while (out.size() % 4 != 0) out.push_back(' '); // chunks are 4-byte aligned (GLB spec)
    const size_t binStart = 20 + size_t(readU32(bytes.data() + 12));
    const size_t length = readU32(bytes.data() + 8);
    std::vector<uint8_t> glbOut(12 + 8 + out.size());
    auto put32 = [&](size_t at, uint32_t v) { std::memcpy(glbOut.data() + at, &v, 4); };
    put32(0, kGlbMagic);
    put32(4, 2);
    put32(12, uint32_t(out.size()));
    put32(16, kGlbChunkJson);
    std::memcpy(glbOut.data() + 20, out.data(), out.size());
    if (binStart < length)
        glbOut.insert(glbOut.end(), bytes.begin() + binStart, bytes.begin() + length);
    put32(8, uint32_t(glbOut.size()));
    return glbOut;
}

World loadModel(std::span<const uint8_t> bytes, const std::string& name, FileAccess access,
                bool expectGlb) {
    if (bytes.size() > std::numeric_limits<uint32_t>::max())
        fail("{}: {} bytes is larger than the 4 GiB glTF limit", name, bytes.size());
    const bool glb = bytes.size() >= 4 && readU32(bytes.data()) == kGlbMagic;
    if (expectGlb && !glb) {
        if (bytes.size() < 4) fail("{}: truncated GLB: {} bytes", name, bytes.size());
        fail("{}: bad GLB magic (the file does not start with \"glTF\")", name);
    }
    size_t length = bytes.size();
    if (glb)
        length = checkGlb(bytes, name);
    else if (bytes.empty())
        fail("{}: the file is empty", name);

    const std::vector<uint8_t> rewritten = prepareForTinygltf(bytes.first(length), glb);
    const std::span<const uint8_t> original = bytes;
    if (!rewritten.empty()) {
        bytes = rewritten;
        length = rewritten.size();
    }

    tinygltf::TinyGLTF parser;
    parser.SetFsCallbacks(
        {&fsFileExists, &fsExpandFilePath, &fsReadWholeFile, &fsWriteWholeFile, &access});
    parser.SetImageLoader(&loadImageCallback, nullptr);
    tinygltf::Model model;
    std::string err, warn;
    bool ok = false;
    try {
        if (glb)
            ok = parser.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(),
                                             static_cast<unsigned int>(length), access.baseDir);
        else
            ok = parser.LoadASCIIFromString(&model, &err, &warn,
                                            reinterpret_cast<const char*>(bytes.data()),
                                            static_cast<unsigned int>(length), access.baseDir);
    } catch (const std::exception& e) {
        fail("{}: {}", name, oneLine(e.what()));
    }
    if (!ok)
        fail("{}: {}{}", name, oneLine(err.empty() ? "cannot parse the glTF" : err),
             requiredExtensionsHint(rewritten.empty() ? original.first(length) : bytes, glb));
    if (!warn.empty()) logDebug("{}: tinygltf: {}", name, oneLine(warn));
    return Loader(model, name).load();
}

} // namespace

World loadGltfFromMemory(std::span<const uint8_t> bytes, const std::string& nameForErrors) {
    FileAccess access;
    access.memory = true;
    return loadModel(bytes, nameForErrors, access, false);
}

World loadGltf(const std::filesystem::path& path) {
    const std::string name = path.string();
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (ext != ".gltf" && ext != ".glb")
        fail("{}: not a glTF file (the extension must be .gltf or .glb)", name);
    const std::vector<uint8_t> bytes = readFile(path);
    FileAccess access;
    std::error_code ec;
    std::filesystem::path dir = std::filesystem::absolute(path, ec).parent_path();
    access.baseDir = dir.lexically_normal().string();
    while (access.baseDir.size() > 1 && access.baseDir.back() == '/') access.baseDir.pop_back();
    World world = loadModel(bytes, name, access, ext == ".glb");
    world.identity.kind = "gltf";
    world.identity.path = name;
    return world;
}

} // namespace meridian::scene
