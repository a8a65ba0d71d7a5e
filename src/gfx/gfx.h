// The whole thin Vulkan layer in one include (OVERVIEW.md describes it).
#pragma once

#include "gfx/commands.h"
#include "gfx/context.h"
#include "gfx/memory.h"
#include "gfx/pipelines.h"
#include "gfx/resources.h"
#include "gfx/shaders.h"
#include "gfx/sync.h"
#include "gfx/timer.h"
#include "gfx/transfer.h"
#include "gfx/vulkan.h"
