# Benchmarks: bench/NAME.cpp -> bench_NAME. They print figures (and JSON with --json,
# bench/bench_report.h); tests never assert on time. They are plain programs with their own
# timing (GPU timestamp queries, steady_clock), so no benchmark framework is linked.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(bench_${name} ${src})
  target_link_libraries(bench_${name} PRIVATE meridian_tools meridian_reference meridian_bake)
  meridian_warnings(bench_${name})
  add_dependencies(bench_${name} meridian_shaders meridian_data)
endforeach()
