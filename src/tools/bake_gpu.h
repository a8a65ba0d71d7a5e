// The baker's GPU path (docs/baker.md, "GPU bake"): the per-time relight and projection sums of
// every batch as Vulkan compute (shaders/bake_relight.comp.glsl, bake_project.comp.glsl, whose
// formulas are the CPU path's: shaders/shared/bake_relight.h), in sub-batches of probes within a
// device-memory budget. `bake --device gpu|cpu|auto` chooses it.
#pragma once

#include "bake/stages.h"
#include "gfx/gfx.h"

#include <cstddef>
#include <optional>
#include <string>
#include <unordered_map>

namespace meridian::tools {

// Device memory of one sub-batch: its hits' G-buffer, their shading at every time, the probes'
// sums, and the shadow maps of one time with the lattice tiles, binned triangles and bins they
// are rendered from (docs/baker.md, "GPU bake").
inline constexpr size_t kGpuBatchBudgetBytes = size_t(128) << 20;

// Bytes the GPU path adds to the bake's peak memory (the host copies of one sub-batch's arrays:
// the budget, once more for the staging of the uploads).
inline constexpr size_t kGpuHostBytes = 2 * kGpuBatchBudgetBytes;

class GpuShading final : public bake::detail::ShadingDevice {
  public:
    // Loads the two compute pipelines on `ctx` (which must outlive this).
    explicit GpuShading(gfx::Context& ctx, size_t budgetBytes = kGpuBatchBudgetBytes);
    ~GpuShading() override;
    GpuShading(const GpuShading&) = delete;
    GpuShading& operator=(const GpuShading&) = delete;

    bool rendersShadows() const override { return true; }
    void relightAndSum(const bake::detail::ShadingJob& job, std::vector<float>& sums,
                       double& shadowSeconds, double& relightSeconds,
                       double& projectionSeconds) override;

    // Renders every tile of `raster` with bake_shadow.comp and reads the depths back (tile i at
    // [i * 64 * 64], rows of 64): for the test against the CPU's rasterizeTile.
    std::vector<float> renderTiles(const bake::detail::ShadowRaster& raster);

    // The most device memory one sub-batch held (bytes) and the number of sub-batches run.
    size_t peakBytes() const { return peakBytes_; }
    size_t subBatches() const { return subBatches_; }
    // Lattice tiles rendered on the device (a tile shared by two sub-batches counts twice).
    size_t tilesRendered() const { return tilesRendered_; }

  private:
    struct Range {
        size_t first = 0, end = 0; // probes
    };
    std::vector<Range> planSubBatches(const bake::detail::ShadingJob& job) const;
    void runSubBatch(const bake::detail::ShadingJob& job, Range range, std::vector<float>& sums,
                     double* seconds);
    // Renders the tiles of the sub-batch's device maps at time t and assembles the maps into
    // `depths` (frames[i].offset where sector first + i starts); returns the device bytes held.
    size_t renderShadows(const bake::detail::ShadingJob& job, size_t t, uint32_t first,
                         uint32_t last, const std::vector<shared::BakeShadowFrame>& frames,
                         const gfx::Buffer& depths);
    void uploadCube(const bake::CubeLayout& cube);

    gfx::Context& ctx_;
    size_t budget_;
    gfx::Shader relightShader_, projectShader_, shadowShader_, assembleShader_;
    gfx::Pipeline relight_, project_, shadow_, assemble_;
    // Per time of the current job: lattice tile key -> index into its raster's tiles.
    std::vector<std::unordered_map<uint64_t, uint32_t>> rasterTiles_;
    uint32_t cubeResolution_ = 0;
    gfx::Buffer cubeDirection_, cubeSolidAngle_, cubeBasisWeight_;
    size_t peakBytes_ = 0, subBatches_ = 0, tilesRendered_ = 0;
};

// `bake --device`: what was asked and what runs.
enum class BakeDevice { Cpu, Gpu, Auto };
// "cpu", "gpu", "auto"; nullopt for anything else.
std::optional<BakeDevice> parseBakeDevice(const std::string& text);

struct BakeDeviceChoice {
    bool gpu = false;
    std::string line; // "bake: device gpu (auto: NVIDIA ..., discrete GPU)"
};
// auto: the GPU when the device createContext would choose is a discrete or integrated GPU, the
// CPU on lavapipe or any other CPU device, or when there is no Vulkan device.
BakeDeviceChoice chooseBakeDevice(BakeDevice requested);

} // namespace meridian::tools
