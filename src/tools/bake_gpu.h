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

namespace meridian::tools {

// Device memory of one sub-batch: its hits' G-buffer, their shading at every time, the probes'
// sums, and the shadow maps of one time (docs/baker.md, "GPU bake").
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

    void relightAndSum(const bake::detail::ShadingJob& job, std::vector<float>& sums,
                       double& relightSeconds, double& projectionSeconds) override;

    // The most device memory one sub-batch held (bytes) and the number of sub-batches run.
    size_t peakBytes() const { return peakBytes_; }
    size_t subBatches() const { return subBatches_; }

  private:
    struct Range {
        size_t first = 0, end = 0; // probes
    };
    std::vector<Range> planSubBatches(const bake::detail::ShadingJob& job) const;
    void runSubBatch(const bake::detail::ShadingJob& job, Range range, std::vector<float>& sums,
                     double& relightSeconds, double& projectionSeconds);
    void uploadCube(const bake::CubeLayout& cube);

    gfx::Context& ctx_;
    size_t budget_;
    gfx::Shader relightShader_, projectShader_;
    gfx::Pipeline relight_, project_;
    uint32_t cubeResolution_ = 0;
    gfx::Buffer cubeDirection_, cubeSolidAngle_, cubeBasisWeight_;
    size_t peakBytes_ = 0, subBatches_ = 0;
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
