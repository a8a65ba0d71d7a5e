# One GoogleTest executable per folder: tests/NAME/*.cpp -> test_NAME, linked against the library
# that folder tests. Tests that run the command line find it through $MERIDIAN_BIN.
find_package(GTest REQUIRED)
include(GoogleTest)

# Paths the tests need are compiled into the shared test main (tests/support/test_main.cpp), which
# sets them in the environment unless already set, so a test binary runs the same under CTest and
# by hand. Sanitizer options are set by the Makefile's test-asan target.
function(meridian_test_folder name lib)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${name} ${sources})
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(test_${name} PRIVATE ${lib} GTest::gtest GTest::gmock)
  if(MERIDIAN_SANITIZE)
    # Tests that measure the process's own memory (the soak tests) are not built under the
    # sanitizers: ASan's quarantine and shadow memory, not the program, would set the figure.
    target_compile_definitions(test_${name} PRIVATE MERIDIAN_SANITIZED=1)
  endif()
  # Only the shared main knows the paths, so that the test objects do not depend on them.
  add_library(test_main_${name} OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/support/test_main.cpp)
  target_link_libraries(test_main_${name} PRIVATE GTest::gtest)
  target_compile_definitions(test_main_${name} PRIVATE
    MERIDIAN_TEST_BIN="$<TARGET_FILE:meridian>"
    MERIDIAN_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    MERIDIAN_TEST_OUT_DIR="${CMAKE_BINARY_DIR}/test-out")
  target_sources(test_${name} PRIVATE $<TARGET_OBJECTS:test_main_${name}>)
  meridian_warnings(test_${name})
  add_dependencies(test_${name} meridian meridian_shaders meridian_data)
  gtest_discover_tests(test_${name}
    DISCOVERY_TIMEOUT 120
    PROPERTIES TIMEOUT 900)
endfunction()

meridian_test_folder(core meridian_core)
# The Draco and meshopt tests encode their files; TinyGLTF before draco (CMakeLists.txt, module scene).
meridian_test_folder(scene 
  "meridian_scene;TinyGLTF::TinyGLTF;draco::draco;meshoptimizer::meshoptimizer")
meridian_test_folder(probes meridian_probes)
meridian_test_folder(bake meridian_bake)
meridian_test_folder(gfx meridian_gfx)
meridian_test_folder(render "meridian_render;meridian_reference;meridian_bake")
meridian_test_folder(runtime "meridian_runtime;meridian_bake")
meridian_test_folder(app meridian_tools)

# No function over ~120 lines outside tests (issue 12): scripts/check-function-length.py, with
# the known long functions still to be split listed in scripts/function-length-allow.txt.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# The repository explains itself (docs/design.md): no citation of a missing file or heading, and no
# #include outside the module matrix (cmake/module-matrix.txt).
add_test(NAME DocCitations
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/check-citations.py ${CMAKE_SOURCE_DIR})
add_test(NAME ModuleMatrix
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/check-includes.py ${CMAKE_SOURCE_DIR})
add_test(NAME FunctionLength
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/check-function-length.py
          --allow ${CMAKE_SOURCE_DIR}/scripts/function-length-allow.txt ${CMAKE_SOURCE_DIR})

# The installed package (cmake/Install.cmake, docs/install.md): install into a temporary prefix,
# copy it, run the copied program without MERIDIAN_* variables, and configure tests/consumer/
# against it with find_package(Meridian CONFIG).
add_test(NAME package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_BINARY_DIR}/test-out/package -DGENERATOR=${CMAKE_GENERATOR}
          -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(package PROPERTIES TIMEOUT 600)

# A sharded bake on a real scheduler (docs/baker.md, "A farm"): the test starts a single-node
# Slurm cluster (slurm-wlm, munge), submits the array job of 4 shards and the merge job, and
# compares the merged file with the single-process bake byte for byte; fails when Slurm cannot
# start. Needs root (CI runs as root).
add_test(NAME farm
  COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/farm/test-slurm.sh $<TARGET_FILE:meridian>
          ${CMAKE_BINARY_DIR}/test-out/farm)
set_tests_properties(farm PROPERTIES LABELS farm TIMEOUT 900)

# The Python reader (python/meridian_mbake.py) against the C++ reader through its C API
# (Meridian::mbake_c, ctypes): the example bake and a small town bake (docs/engine-integration.md).
add_test(NAME python_mbake
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_mbake_py.py
          --meridian $<TARGET_FILE:meridian> --lib $<TARGET_FILE:meridian_mbake_c>
          --example ${CMAKE_CURRENT_SOURCE_DIR}/data/example/example.mbake
          --work ${CMAKE_BINARY_DIR}/test-out/python_mbake)
set_tests_properties(python_mbake PROPERTIES TIMEOUT 600)
