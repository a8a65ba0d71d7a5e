// libFuzzer target for the glTF loader (`make fuzz`): any byte string is either a world or one
// meridian::Error; a crash, a sanitizer report, a leak or a hang is a bug in the loader. It loads
// from memory only (external URIs are refused), so it writes and reads no files.
#include "core/error.h"
#include "core/log.h"
#include "scene/scene.h"

#include <cstddef>
#include <cstdint>
#include <span>

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    // Warnings for unsupported features would flood the fuzzer's output.
    meridian::setLogLevel(meridian::LogLevel::Error);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        const meridian::World world =
            meridian::scene::loadGltfFromMemory(std::span<const uint8_t>(data, size), "fuzz-input");
        // What the loader promises about a world it returns: valid indices, one attribute of
        // each kind per vertex, and materials in range.
        for (const meridian::Mesh& mesh : world.meshes) {
            if (mesh.indices.size() % 3 != 0 || mesh.normals.size() != mesh.positions.size() ||
                mesh.tangents.size() != mesh.positions.size() ||
                mesh.uvs.size() != mesh.positions.size() || mesh.material >= world.materials.size())
                __builtin_trap();
            for (uint32_t index : mesh.indices)
                if (index >= mesh.positions.size()) __builtin_trap();
        }
        for (const meridian::Instance& inst : world.instances)
            if (inst.mesh >= world.meshes.size()) __builtin_trap();
        (void)world.bounds();
    } catch (const meridian::Error&) {
        // The expected outcome for malformed input.
    }
    return 0;
}
