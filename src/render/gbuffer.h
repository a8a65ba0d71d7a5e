// G-buffer pass: rasterizes the scene once into albedo, normal (with normal maps) + roughness,
// world position + distance, and depth (shaders/gbuffer.*.glsl). Every pass of the frame has the
// same lifecycle (render/pass.h): create, resize (targets for an extent), record, destroy.
#pragma once

#include "gfx/gfx.h"
#include "render/scene_gpu.h"
#include "shaders/shared/frame.h"

namespace meridian::render {

struct GBufferPass {
    gfx::Shader vs, fs;
    gfx::Pipeline pipeline;
    gfx::Image albedo;    // R8G8B8A8_SRGB: linear albedo stored sRGB-encoded, a = wetness
    gfx::Image normal;    // R16G16B16A16_SFLOAT: world normal, a = roughness
    gfx::Image position;  // R32G32B32A32_SFLOAT: world position, a = distance (0 = no geometry)
    gfx::Image depth;     // D32_SFLOAT
    gfx::Image noWorldAo; // 1x1 R32G32_SFLOAT bound when no world-AO texture is given
    VkSampler pointSampler = VK_NULL_HANDLE;
    VkExtent2D extent{0, 0};
};

inline constexpr VkFormat kAlbedoFormat = VK_FORMAT_R8G8B8A8_SRGB;
inline constexpr VkFormat kNormalFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
inline constexpr VkFormat kPositionFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
inline constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

GBufferPass createGBufferPass(gfx::Context& ctx);
void resize(gfx::Context& ctx, GBufferPass& pass, VkExtent2D extent);
// Writes albedo, normal, position and depth (their records say so: readers declare their use).
// `worldAo` (render/world_ao.h WorldAoTexture::height, in
// SHADER_READ_ONLY_OPTIMAL) masks the rain's wetness by exposure when push.exposure.z is 1
// (setRainExposure); without it push.exposure.z must be 0.
// Timer scope "gbuffer".
void record(VkCommandBuffer cmd, GBufferPass& pass, const SceneGpu& scene,
            const shared::GBufferPush& push, const gfx::Image* worldAo = nullptr,
            gfx::GpuTimer* timer = nullptr);
void destroy(gfx::Context& ctx, GBufferPass& pass);

} // namespace meridian::render
