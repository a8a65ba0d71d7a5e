// Drives the renderer's own G-buffer pass on a hand-made world, for the tests of the passes that
// read the G-buffer (SSAO, SSR) and for bench/ssao.cpp: the scene uploaded once, the G-buffer
// recorded for a camera, and read-backs.
#pragma once

#include "bake/maps.h"
#include "core/image.h"
#include "gfx/gfx.h"
#include "render/camera.h"
#include "render/gbuffer.h"
#include "render/scene_gpu.h"
#include "render/world_ao.h"
#include "scene/raytrace.h"

namespace meridian::test {

struct GBufferHarness {
    gfx::Context& ctx;
    FlatScene flat;
    render::SceneGpu scene;
    render::GBufferPass gbuffer;
    // With useWorldAo(): the world-AO texture whose rain exposure masks the wetness.
    render::WorldAoTexture worldAo;
    render::WorldAoSettings worldAoSettings;

    GBufferHarness(gfx::Context& c, const World& world) : ctx(c), flat(flatten(world)) {
        scene = render::createSceneGpu(ctx, world, flat);
        gbuffer = render::createGBufferPass(ctx);
    }
    ~GBufferHarness() {
        render::destroy(ctx, worldAo);
        render::destroy(ctx, gbuffer);
        render::destroy(ctx, scene);
    }
    GBufferHarness(const GBufferHarness&) = delete;
    GBufferHarness& operator=(const GBufferHarness&) = delete;

    static mat4 viewProj(const render::Camera& cam, VkExtent2D e) {
        return cam.projection(float(e.width) / float(e.height)) * cam.view();
    }
    // Resizes the targets; call before recording.
    void prepare(VkExtent2D e) { render::resize(ctx, gbuffer, e); }
    // Builds the world maps as the baker does (bake/maps.h) and uploads them as the frame does
    // (render/world_ao.h), for record().
    void useWorldAo(const render::WorldAoSettings& settings = {}) {
        render::destroy(ctx, worldAo);
        worldAoSettings = settings;
        const scene::RayScene rays(flat);
        worldAo = render::createWorldAo(ctx, bake::buildWorldMaps(rays, flat.bounds), settings);
    }
    void record(VkCommandBuffer cmd, const render::Camera& cam, float wetness = 0.0f) {
        shared::GBufferPush push{viewProj(cam, gbuffer.extent), vec4(cam.position, wetness)};
        if (worldAo.height.image) render::setRainExposure(push, worldAo, worldAoSettings);
        render::record(cmd, gbuffer, scene, push, worldAo.height.image ? &worldAo.height : nullptr);
    }
    ImageF read(const gfx::Image& img) const {
        ImageF out;
        out.width = img.extent.width;
        out.height = img.extent.height;
        out.rgba = gfx::readImageFloat(ctx, img);
        return out;
    }
};

} // namespace meridian::test
