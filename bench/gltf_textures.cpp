// glTF texture loading benchmark (docs/gltf.md, "Textures"): a generated .gltf whose materials use
// many texture entries over few images (like a well-known atrium scene: 300 entries over 68
// images). Prints the load time, the World's texture bytes against the images' decoded size, and
// the peak resident memory of a process that only loads the file (the generator re-runs itself
// with --load, so that writing the file does not count).
//   bench_gltf_textures [--images N] [--entries N] [--side PIXELS] [--dir DIR]
#include "core/file.h"
#include "scene/scene.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

using namespace meridian;

namespace {

// The peak resident set of this process image (VmHWM: reset by exec, unlike ru_maxrss).
double peakMiB() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line))
        if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0; // kB
    return 0.0;
}

} // namespace

// Loads the file and prints the figures.
int load(const std::filesystem::path& file) {
    const double before = peakMiB();
    const auto t0 = std::chrono::steady_clock::now();
    const World world = scene::loadGltf(file);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    size_t textureBytes = 0;
    for (const Texture& t : world.textures) textureBytes += t.rgba.size();
    fmt::print("  load: {:.3f} s\n", seconds);
    fmt::print("  world textures: {} ({:.1f} MiB)\n", world.textures.size(),
               double(textureBytes) / (1024.0 * 1024.0));
    fmt::print("  peak resident memory: {:.1f} MiB before loading, {:.1f} MiB after\n", before,
               peakMiB());
    return 0;
}

int main(int argc, char** argv) {
    if (argc == 3 && !std::strcmp(argv[1], "--load")) return load(argv[2]);
    int images = 68, entries = 300, side = 512;
    std::filesystem::path dir = std::filesystem::temp_directory_path() / "meridian-bench-gltf";
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--images"))
            images = std::atoi(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--entries"))
            entries = std::atoi(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--side"))
            side = std::atoi(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--dir"))
            dir = argv[i + 1];
    }
    std::filesystem::create_directories(dir);
    const std::filesystem::path file = dir / "textures.gltf";

    // A quad and `images` noise textures (PNG compresses noise poorly, like photographs).
    {
        World w;
        Mesh m;
        m.positions = {vec3(0, 0, 0), vec3(1, 0, 0), vec3(1, 1, 0), vec3(0, 1, 0)};
        m.normals.assign(4, vec3(0, 0, 1));
        m.uvs = {vec2(0, 0), vec2(1, 0), vec2(1, 1), vec2(0, 1)};
        m.indices = {0, 1, 2, 0, 2, 3};
        w.meshes.push_back(m);
        w.instances.push_back({0, mat4(1.0f)});
        uint32_t state = 12345;
        for (int i = 0; i < images; ++i) {
            Texture t;
            t.name = fmt::format("image{}", i);
            t.width = t.height = uint32_t(side);
            t.rgba.resize(size_t(side) * side * 4);
            for (uint8_t& b : t.rgba) {
                state = state * 1664525u + 1013904223u;
                b = uint8_t(state >> 24);
            }
            w.textures.push_back(std::move(t));
            Material mat;
            mat.baseColorTexture = i;
            w.materials.push_back(mat);
        }
        scene::saveGltf(w, file);
    }
    // `entries` texture entries over the images, each used by one more material.
    {
        nlohmann::json j = nlohmann::json::parse(readTextFile(file));
        j["textures"] = nlohmann::json::array();
        j["materials"] = nlohmann::json::array();
        for (int e = 0; e < entries; ++e) {
            j["textures"].push_back({{"source", e % images}, {"sampler", 0}});
            j["materials"].push_back(
                {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", e}}}}}});
        }
        writeFileAtomic(file, j.dump());
    }

    const double decoded = double(images) * side * side * 4 / (1024.0 * 1024.0);
    fmt::print("gltf textures: {} entries over {} images of {}x{} ({:.1f} MiB decoded)\n", entries,
               images, side, side, decoded);
    std::fflush(stdout);
    const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
    const std::string path = file.string();
    execl(self.c_str(), self.c_str(), "--load", path.c_str(), static_cast<char*>(nullptr));
    fmt::print(stderr, "bench_gltf_textures: cannot run {} --load\n", self);
    return 1;
}
