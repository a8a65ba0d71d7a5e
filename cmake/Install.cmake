# `cmake --install`: the program with its shaders and data, the engine headers under
# include/meridian/, and a CMake package so that an engine's build can do
#     find_package(Meridian CONFIG REQUIRED)
#     target_link_libraries(game PRIVATE Meridian::mbake)
# Installed layout (docs/install.md):
#     <prefix>/bin/meridian
#     <prefix>/share/meridian/shaders/*.spv    found from <exe>/../share/meridian (gfx/shaders.cpp)
#     <prefix>/share/meridian/data/...         likewise (core/file.cpp dataPath)
#     <prefix>/include/meridian/*.h
#     <prefix>/lib/libmeridian_mbake_c.so*         the C API (Meridian::mbake_c)
#     <prefix>/lib/cmake/Meridian/MeridianConfig.cmake, ...Version.cmake, ...Targets.cmake
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Meridian::mbake: the dependency-free bake reader, header-only (an INTERFACE target). The same
# target serves the build tree (Meridian::mbake is an alias) and the installed package.
add_library(meridian_mbake INTERFACE)
add_library(Meridian::mbake ALIAS meridian_mbake)
# mbake.h includes the shared formula headers as "shaders/shared/NAME.h": from the source tree's
# root in the build tree, from include/meridian/ once installed.
target_include_directories(meridian_mbake INTERFACE
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/meridian>)
target_compile_features(meridian_mbake INTERFACE cxx_std_17)
set_target_properties(meridian_mbake PROPERTIES EXPORT_NAME mbake)

# Meridian::mbake_c: the C API (include/meridian/mbake_c.h) over mbake.h, a shared library so that
# C programs and other languages load it without a C++ runtime of their own (docs/engine-integration.md).
# Built with mbake.h's own vector types (no glm), like an engine's build; only the C API is exported.
add_library(meridian_mbake_c SHARED ${CMAKE_SOURCE_DIR}/src/mbake_c/mbake_c.cpp)
add_library(Meridian::mbake_c ALIAS meridian_mbake_c)
target_link_libraries(meridian_mbake_c PRIVATE meridian_mbake)
target_compile_definitions(meridian_mbake_c PRIVATE MERIDIAN_MBAKE_C_BUILD=1)
target_include_directories(meridian_mbake_c PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(meridian_mbake_c PROPERTIES EXPORT_NAME mbake_c
  OUTPUT_NAME meridian_mbake_c CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
meridian_warnings(meridian_mbake_c)
if(MERIDIAN_SANITIZE)
  # The library is loaded by programs that are not instrumented (python3 through ctypes in CTest
  # python_mbake, the C consumer of CTest package): an ASan-instrumented library there aborts
  # ("ASan runtime does not come first"). The reader it wraps (mbake.h) runs instrumented inside
  # `meridian` and its tests.
  target_compile_options(meridian_mbake_c PRIVATE -fno-sanitize=all)
  target_link_options(meridian_mbake_c PRIVATE -fno-sanitize=all)
endif()

install(TARGETS meridian RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_BINARY_DIR}/shaders/ DESTINATION ${CMAKE_INSTALL_DATADIR}/meridian/shaders
  FILES_MATCHING PATTERN "*.spv" PATTERN "test_*" EXCLUDE)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/meridian/data)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/include/meridian DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
install(DIRECTORY ${CMAKE_SOURCE_DIR}/shaders/shared/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/meridian/shaders/shared FILES_MATCHING PATTERN "*.h")

install(TARGETS meridian_mbake meridian_mbake_c EXPORT MeridianTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT MeridianTargets NAMESPACE Meridian::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Meridian)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/MeridianConfig.cmake.in
  ${CMAKE_BINARY_DIR}/MeridianConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Meridian
  PATH_VARS CMAKE_INSTALL_BINDIR)
# The reader follows the file format: a newer minor version reads what an older one wrote.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/MeridianConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_BINARY_DIR}/MeridianConfig.cmake ${CMAKE_BINARY_DIR}/MeridianConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Meridian)
