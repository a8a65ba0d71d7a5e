// Every uniform block and push-constant block of every compiled shader has the size of the C++
// struct the renderer fills for it (shaders/shared/*.h), read from the SPIR-V itself (gfx
// reflection), so a member added on one side only fails here even before a frame is drawn. The
// C++ side also checks each struct's size at compile time (SHARED_SIZE_CHECK); this test closes
// the loop with what glslc actually laid out. No device is needed.
#include "core/file.h"
#include "gfx/shaders.h"
#include "shaders/shared/atmosphere.h"
#include "shaders/shared/fog.h"
#include "shaders/shared/frame.h"
#include "shaders/shared/probe_gi.h"
#include "shaders/shared/rain.h"
#include "shaders/shared/ssao.h"
#include "shaders/shared/ssr.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace meridian {
namespace {

std::vector<uint32_t> readSpirv(const std::filesystem::path& path) {
    const std::vector<uint8_t> bytes = readFile(path);
    std::vector<uint32_t> words(bytes.size() / 4);
    std::memcpy(words.data(), bytes.data(), words.size() * 4);
    return words;
}

// Uniform block name (GLSL `uniform NAME { ... }`) -> the C++ struct's size.
const std::map<std::string, size_t> kUniformBlocks = {
    {"LightingBlock", sizeof(shared::LightingConstants)},
    {"ProbeBlock", sizeof(shared::ProbeGiConstants)},
    {"FogBlock", sizeof(shared::FogConstants)},
    {"RainBlock", sizeof(shared::RainConstants)},
    {"SsaoBlock", sizeof(shared::SsaoConstants)},
    {"SsrBlock", sizeof(shared::SsrConstants)},
    {"AtmosphereBlock", sizeof(shared::AtmosphereConstants)},
    {"SunBlock", sizeof(shared::AtmosphereConstants)},
    {"NightBlock", sizeof(shared::AtmosphereConstants)},
};

// Shaders whose push-constant block is a shared struct (the others push small local structs whose
// size pushConstants() checks at record time).
const std::map<std::string, size_t> kPushBlocks = {
    {"gbuffer.vert", sizeof(shared::GBufferPush)},
    {"gbuffer.frag", sizeof(shared::GBufferPush)},
    {"tonemap.frag", sizeof(shared::ToneMapPush)},
};

TEST(UniformLayout, EveryBlockMatchesItsCppStruct) {
    const std::filesystem::path dir = gfx::shaderDirectory();
    ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir << " is not a folder";
    int blocks = 0, pushBlocks = 0;
    std::set<std::string> seen;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        if (entry.path().extension() != ".spv") continue;
        const std::string name = entry.path().stem().string(); // "lighting.frag"
        const gfx::ShaderReflection r = gfx::reflectShader(readSpirv(entry.path()), name);
        for (const gfx::ShaderBinding& b : r.bindings) {
            // Constant blocks are uniform buffers, or read-only storage buffers in the shaders
            // whose uniforms lavapipe would recompile for (docs/gfx.md): both are checked.
            const bool constantStorage = b.type == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER &&
                                         kUniformBlocks.count(b.name) != 0;
            if (b.type != VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER && !constantStorage) continue;
            const auto it = kUniformBlocks.find(b.name);
            ASSERT_NE(it, kUniformBlocks.end())
                << name << ": uniform block '" << b.name << "' (binding " << b.binding
                << ") has no C++ struct listed in this test: add it and a SHARED_SIZE_CHECK";
            EXPECT_EQ(b.blockSize, it->second)
                << name << ": uniform block '" << b.name << "' is " << b.blockSize
                << " bytes in SPIR-V, its C++ struct " << it->second;
            seen.insert(b.name);
            ++blocks;
        }
        const auto push = kPushBlocks.find(name);
        if (push != kPushBlocks.end()) {
            EXPECT_EQ(r.pushConstantSize, push->second)
                << name << ": push constants are " << r.pushConstantSize
                << " bytes in SPIR-V, the C++ struct " << push->second;
            ++pushBlocks;
        }
    }
    // Every listed block is used by some shader (a stale entry would check nothing).
    for (const auto& [block, size] : kUniformBlocks)
        EXPECT_TRUE(seen.count(block)) << "no compiled shader declares uniform block " << block;
    EXPECT_GE(blocks, 15) << "too few uniform blocks found in " << dir;
    EXPECT_EQ(pushBlocks, int(kPushBlocks.size())) << "a listed shader is missing from " << dir;
}

TEST(UniformLayout, ReflectionReadsTheBlockSize) {
    // One block checked by hand: the lighting pass's constants are 576 bytes (frame.h offsets).
    const std::filesystem::path path = gfx::shaderDirectory() / "lighting.frag.spv";
    const gfx::ShaderReflection r = gfx::reflectShader(readSpirv(path), "lighting.frag");
    bool found = false;
    for (const gfx::ShaderBinding& b : r.bindings)
        if (b.binding == 7) {
            found = true;
            // A read-only storage buffer: lavapipe would recompile the shader every frame if
            // this per-frame block were a uniform block steering branches (docs/gfx.md).
            EXPECT_EQ(b.type, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
            EXPECT_EQ(b.blockSize, 576u);
        } else if (b.type != VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER &&
                   b.type != VK_DESCRIPTOR_TYPE_STORAGE_BUFFER) {
            EXPECT_EQ(b.blockSize, 0u) << "binding " << b.binding << " is not a uniform block";
        }
    EXPECT_TRUE(found);
}

} // namespace
} // namespace meridian
