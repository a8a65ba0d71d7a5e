cmake_minimum_required(VERSION 3.25)
project(meridian VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(MERIDIAN_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(MERIDIAN_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(MERIDIAN_TESTS "Build the tests" ON)
option(MERIDIAN_BENCH "Build the benchmarks" ON)

if(MERIDIAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Vulkan 1.3 REQUIRED COMPONENTS glslc)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(draco REQUIRED) # KHR_draco_mesh_compression (docs/gltf.md)
find_package(meshoptimizer REQUIRED) # EXT_meshopt_compression
find_package(tinyexr REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fmt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(SPIRV_CROSS REQUIRED IMPORTED_TARGET spirv-cross-c-shared)

include(cmake/Modules.cmake)
include(cmake/Shaders.cmake)

# volk: the loader is compiled here (Debian ships only volk.h and volk.c).
add_library(volk STATIC /usr/include/volk.c)
target_compile_definitions(volk PUBLIC VK_NO_PROTOTYPES)
target_include_directories(volk PUBLIC /usr/include)
target_link_libraries(volk PUBLIC Vulkan::Headers ${CMAKE_DL_LIBS})
set_target_properties(volk PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Recast/Detour ship no CMake config.
add_library(recast INTERFACE)
target_include_directories(recast INTERFACE /usr/include/recastnavigation)
target_link_libraries(recast INTERFACE Recast Detour)

include(cmake/Viewer.cmake)

meridian_shaders(meridian_shaders ${CMAKE_SOURCE_DIR}/shaders)

# One library per module; dependencies point one way (docs/design.md, "Architecture"; the allowed
# includes are checked by tests/architecture: cmake/module-matrix.txt).
meridian_module(core
  PUBLIC glm::glm fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::STB tinyexr::tinyexr)
# Inside the program the shared headers and include/meridian/mbake.h use glm (engines get
# shaders/shared/minivec.h instead); one choice for every object keeps the types the same.
target_compile_definitions(meridian_core PUBLIC MERIDIAN_VERSION="${PROJECT_VERSION}"
  MERIDIAN_MBAKE_WITH_GLM=1)
# The source tree's path is compiled into the one file that falls back to it (core/file.cpp), not
# into every object: objects stay independent of where the checkout lies (ccache hits across
# checkouts, and a copied binary does not depend on it except as the last fallback).
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/core/file.cpp PROPERTIES
  COMPILE_DEFINITIONS MERIDIAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
meridian_module(probes PUBLIC meridian_core PRIVATE PkgConfig::STB)
# libdraco carries a copy of another tinygltf version (its glTF transcoder): TinyGLTF comes
# before draco on every link line, so the program binds to Debian's tinygltf 2.7.
meridian_module(scene PUBLIC meridian_core embree TBB::tbb PRIVATE TinyGLTF::TinyGLTF recast
  draco::draco meshoptimizer::meshoptimizer)
meridian_module(bake PUBLIC meridian_probes meridian_scene embree TBB::tbb)
# The shadow lattice rasterizer and the relight must not fuse a multiply and an add into an FMA
# (shaders/shared/bake_shadow.h, bake_relight.h): the GPU path evaluates them unfused.
set_source_files_properties(src/bake/lattice.cpp src/bake/relight.cpp
  TARGET_DIRECTORY meridian_bake PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
meridian_module(gfx PUBLIC meridian_core volk PRIVATE PkgConfig::SPIRV_CROSS)
meridian_module(render PUBLIC meridian_gfx meridian_probes)
meridian_module(runtime PUBLIC meridian_render meridian_probes)
meridian_module(reference PUBLIC meridian_scene meridian_core)
meridian_module(tools PUBLIC meridian_runtime meridian_bake meridian_scene)
if(MERIDIAN_HAS_VIEWER)
  meridian_module(viewer PUBLIC meridian_tools meridian_imgui)
endif()

file(GLOB MERIDIAN_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/app/*.cpp)
add_executable(meridian ${MERIDIAN_APP_SOURCES})
target_link_libraries(meridian PRIVATE meridian_tools CLI11::CLI11)
if(MERIDIAN_HAS_VIEWER)
  target_link_libraries(meridian PRIVATE meridian_viewer)
  target_compile_definitions(meridian PRIVATE MERIDIAN_HAS_VIEWER=1)
endif()
meridian_warnings(meridian)
add_dependencies(meridian meridian_shaders meridian_data)
include(cmake/Install.cmake)

# Data (weather presets, ...) next to the binary so that bin/../data is found from any build folder.
file(GLOB_RECURSE MERIDIAN_DATA_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/data/*)
add_custom_target(meridian_data ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_SOURCE_DIR}/data ${CMAKE_BINARY_DIR}/data
  DEPENDS ${MERIDIAN_DATA_FILES})

if(MERIDIAN_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MERIDIAN_BENCH AND NOT MERIDIAN_SANITIZE)
  add_subdirectory(bench)
endif()
if(MERIDIAN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
