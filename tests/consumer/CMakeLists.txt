# A tiny engine-side project built against an installed Meridian (tests/consumer/run.cmake installs
# it into a temporary prefix and configures this with CMAKE_PREFIX_PATH pointing there). It uses
# only what an engine would: find_package(Meridian CONFIG) and the Meridian::mbake (C++) and
# Meridian::mbake_c (C) targets.
cmake_minimum_required(VERSION 3.20)
project(meridian_consumer LANGUAGES C CXX)

find_package(Meridian 0.1 CONFIG REQUIRED)

# The package gives a header-only target whose headers are the installed ones, and the program.
if(NOT TARGET Meridian::mbake)
  message(FATAL_ERROR "find_package(Meridian) did not define Meridian::mbake")
endif()
get_target_property(type Meridian::mbake TYPE)
get_target_property(includes Meridian::mbake INTERFACE_INCLUDE_DIRECTORIES)
get_target_property(features Meridian::mbake INTERFACE_COMPILE_FEATURES)
if(NOT type STREQUAL "INTERFACE_LIBRARY")
  message(FATAL_ERROR "Meridian::mbake is a ${type}, not header-only (INTERFACE)")
endif()
if(NOT "${EXPECTED_PREFIX}/include" IN_LIST includes)
  message(FATAL_ERROR "Meridian::mbake includes '${includes}', not ${EXPECTED_PREFIX}/include")
endif()
if(NOT "cxx_std_17" IN_LIST features)
  message(FATAL_ERROR "Meridian::mbake does not ask for C++17 (features: ${features})")
endif()
if(NOT EXISTS "${Meridian_EXECUTABLE}")
  message(FATAL_ERROR "Meridian_EXECUTABLE '${Meridian_EXECUTABLE}' does not exist")
endif()
message(STATUS "Meridian ${Meridian_VERSION}: Meridian::mbake from ${includes}")

# The engine's side of the reader: open a bake, sample it (tests/consumer/sample.cpp).
add_executable(mbake_sample sample.cpp)
target_link_libraries(mbake_sample PRIVATE Meridian::mbake)

# The C API, from a C99 program (tests/consumer/sample_c.c).
if(NOT TARGET Meridian::mbake_c)
  message(FATAL_ERROR "find_package(Meridian) did not define Meridian::mbake_c")
endif()
add_executable(mbake_sample_c sample_c.c)
set_target_properties(mbake_sample_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF LINKER_LANGUAGE C)
target_compile_options(mbake_sample_c PRIVATE -Wall -Wextra -pedantic -Werror)
target_link_libraries(mbake_sample_c PRIVATE Meridian::mbake_c m)
