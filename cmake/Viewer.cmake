# `meridian view`: GLFW 3.3 (X11) + Dear ImGui 1.86 (Debian: libglfw3-dev, libimgui-dev).
# Only the link needs them; nothing here needs a display. When either is missing (or
# MERIDIAN_VIEWER=OFF) the viewer is left out and `meridian view` says so (exit 1); every other
# command and test builds as before.
option(MERIDIAN_VIEWER "Build the interactive viewer (meridian view: GLFW + Dear ImGui)" ON)
set(MERIDIAN_HAS_VIEWER OFF)
if(MERIDIAN_VIEWER)
  find_package(glfw3 3.3 QUIET)
  pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
  # Debian's libimgui.a holds a Vulkan backend compiled against the plain vk* prototypes, which
  # clash with volk: the backend is compiled here with IMGUI_IMPL_VULKAN_NO_PROTOTYPES instead
  # (docs/design.md, "Dependencies"). The system source matches the installed headers; the vendored copy is the
  # same file for 1.86 only.
  set(_imgui_vk_system /usr/share/doc/libimgui-dev/examples/backends/imgui_impl_vulkan.cpp)
  set(_imgui_vk_vendored ${CMAKE_SOURCE_DIR}/third_party/imgui-1.86/imgui_impl_vulkan.cpp)
  set(_imgui_vk "")
  if(EXISTS ${_imgui_vk_system})
    set(_imgui_vk ${_imgui_vk_system})
  elseif(IMGUI_FOUND AND IMGUI_VERSION VERSION_EQUAL 1.86)
    set(_imgui_vk ${_imgui_vk_vendored})
  endif()
  if(NOT glfw3_FOUND)
    message(WARNING "meridian view left out: GLFW 3.3 not found (Debian: libglfw3-dev)")
  elseif(NOT IMGUI_FOUND)
    message(WARNING "meridian view left out: Dear ImGui not found (Debian: libimgui-dev)")
  elseif(NOT _imgui_vk)
    message(WARNING "meridian view left out: no imgui_impl_vulkan.cpp for ImGui ${IMGUI_VERSION}")
  else()
    set(MERIDIAN_HAS_VIEWER ON)
    # The backend, loaded through volk. Static libimgui.a must come before glfw on the link line
    # (--as-needed): this target links its own needs in that order.
    add_library(meridian_imgui STATIC ${_imgui_vk})
    target_compile_definitions(meridian_imgui PUBLIC IMGUI_IMPL_VULKAN_NO_PROTOTYPES)
    target_include_directories(meridian_imgui PUBLIC /usr/include/imgui/backends)
    target_link_libraries(meridian_imgui PUBLIC PkgConfig::IMGUI glfw volk)
    set_target_properties(meridian_imgui PROPERTIES POSITION_INDEPENDENT_CODE ON)
    message(STATUS "meridian view: GLFW ${glfw3_VERSION}, Dear ImGui ${IMGUI_VERSION} "
                   "(Vulkan backend from ${_imgui_vk})")
  endif()
endif()
