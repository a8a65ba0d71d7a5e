// libFuzzer target over the bake reader (include/meridian/mbake.h, the one reader of the format):
// any bytes either open as a valid bake or give mbake::Error; reading sectors and maps and
// sampling a probe of a file that opened never crashes or reads outside the input. Seeded with
// tests/data/example/example.mbake (Makefile `fuzz`).
#include "meridian/mbake.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace meridian;
    try {
        const mbake::File file = mbake::File::openMemory(data, size, "fuzz input");
        const mbake::Header& h = file.header();
        for (size_t i = 0; i < h.sectors.size() && i < 4; ++i) (void)file.readSector(i);
        mbake::HeightGrid grid;
        (void)file.readGrid(mbake::kTagWorldAo, &grid);
        (void)file.readGrid(mbake::kTagRain, &grid);
        const mbake::Sampler sampler(file);
        const float p[3] = {h.grid.originX + h.sectorSize() * 0.5f,
                            h.grid.originY + h.sectorSize() * 0.5f, 0.0f};
        const float n[3] = {0.0f, 0.0f, 1.0f};
        (void)sampler.sample(p, 12.0f, n);
    } catch (const mbake::Error&) {
        // A clear error is the expected outcome for malformed input.
    }
    return 0;
}
