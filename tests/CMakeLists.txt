# One GoogleTest executable per folder: tests/NAME/*.cpp -> test_NAME, linked against the library
# that folder tests. Tests that run the command line find it through $MERIDIAN_BIN.
find_package(GTest REQUIRED)
include(GoogleTest)

set(MERIDIAN_TEST_ENV
  "MERIDIAN_BIN=$<TARGET_FILE:meridian>"
  "MERIDIAN_TEST_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data"
  "MERIDIAN_TEST_OUT=${CMAKE_BINARY_DIR}/test-out"
  "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0"
  "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0"
  "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")

function(meridian_test_folder name lib)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${name} ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_main.cpp)
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(test_${name} PRIVATE ${lib} GTest::gtest GTest::gmock)
  meridian_warnings(test_${name})
  add_dependencies(test_${name} meridian meridian_shaders meridian_data)
  gtest_discover_tests(test_${name}
    DISCOVERY_TIMEOUT 120
    PROPERTIES ENVIRONMENT "${MERIDIAN_TEST_ENV}" TIMEOUT 900)
endfunction()

meridian_test_folder(core meridian_core)
meridian_test_folder(scene meridian_scene)
meridian_test_folder(bake meridian_bake)
meridian_test_folder(gfx meridian_gfx)
meridian_test_folder(render meridian_render)
meridian_test_folder(runtime meridian_runtime)
meridian_test_folder(app meridian_runtime)
