# meridian_shaders(TARGET DIR): compiles every DIR/NAME.STAGE.glsl to
# ${CMAKE_BINARY_DIR}/shaders/NAME.STAGE.spv with glslc. glslc writes a depfile, so a shader is
# rebuilt when any header it includes (shaders/shared/*.h) changes.
#
# The target is Vulkan 1.2 (SPIR-V 1.5), which a 1.3 device runs unchanged and a 1.2 device with
# the KHR extensions of the renderer's 1.3 parts accepts too (docs/gfx.md,
# "Vulkan 1.2 + extensions"): SPIR-V 1.6 (what --target-env=vulkan1.3 emits) is 1.3-only. No
# shader uses anything of 1.6.
function(meridian_shaders target dir)
  file(GLOB shaders CONFIGURE_DEPENDS ${dir}/*.glsl)
  set(outputs)
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/shaders)
  foreach(src ${shaders})
    get_filename_component(file ${src} NAME)
    string(REGEX MATCH "\\.([a-z]+)\\.glsl$" _ ${file})
    set(stage ${CMAKE_MATCH_1})
    if(NOT stage MATCHES "^(vert|frag|comp|geom|tesc|tese)$")
      message(FATAL_ERROR "shader ${file}: name must be NAME.STAGE.glsl with STAGE one of vert frag comp geom tesc tese")
    endif()
    string(REGEX REPLACE "\\.glsl$" ".spv" spv ${file})
    set(out ${CMAKE_BINARY_DIR}/shaders/${spv})
    add_custom_command(
      OUTPUT ${out}
      COMMAND Vulkan::glslc --target-env=vulkan1.2 -fshader-stage=${stage} -O -g
              -I ${dir} -MD -MF ${out}.d -o ${out} ${src}
      DEPENDS ${src}
      DEPFILE ${out}.d
      COMMENT "glslc ${file}"
      VERBATIM)
    list(APPEND outputs ${out})
  endforeach()
  add_custom_target(${target} ALL DEPENDS ${outputs})
endfunction()
