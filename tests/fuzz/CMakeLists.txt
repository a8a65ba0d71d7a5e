# libFuzzer targets (clang only): configure with CXX=clang++ -DMERIDIAN_FUZZ=ON.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE meridian_scene)
  # The Makefile's `fuzz` target runs build-fuzz/tests/fuzz/NAME.
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()

# The loader itself must carry the sanitizers and the coverage instrumentation, or libFuzzer
# explores blindly and out-of-bounds reads inside it go unseen.
target_compile_options(meridian_scene PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
# The weather loader and the strict JSON front end (fuzz_weather) live in core.
target_compile_options(meridian_core PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
