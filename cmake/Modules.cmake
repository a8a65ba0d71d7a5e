# meridian_module(NAME [PUBLIC deps...] [PRIVATE deps...])
# Builds src/NAME/*.cpp into the static library meridian_NAME. New files are picked up without
# editing CMake (CONFIGURE_DEPENDS), so each module owns its own folder.
function(meridian_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
endfunction()

function(meridian_module name)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cpp
       ${CMAKE_SOURCE_DIR}/src/${name}/*/*.cpp)
  if(NOT sources)
    # A module whose folder has no sources yet: an interface target keeps the graph intact.
    add_library(meridian_${name} INTERFACE)
    target_include_directories(meridian_${name} INTERFACE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}
      ${CMAKE_SOURCE_DIR}/include)
    target_link_libraries(meridian_${name} INTERFACE ${ARG_PUBLIC} ${ARG_PRIVATE})
    return()
  endif()
  add_library(meridian_${name} STATIC ${sources})
  target_include_directories(meridian_${name} PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}
    ${CMAKE_SOURCE_DIR}/include)
  target_link_libraries(meridian_${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  set_target_properties(meridian_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  meridian_warnings(meridian_${name})
endfunction()
