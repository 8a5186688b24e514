# lapdeform::view: the interactive viewer. Its model (the session the user edits and what each
# action does) and its script language need no window, so the unit tests and the fuzzers link
# them alone; the window (GLFW and Dear ImGui, with the GLFW and OpenGL 3 backends as Debian's
# libimgui-dev builds them) is lapdeform::view_window, built for the driver when both are found.
# Above lapdeform::options and lapdeform::render; below the driver's `view` command. Included as
# <lapdeform/view/model.h>, <lapdeform/view/script.h> and <lapdeform/view/window.h>.
add_library(lapdeform_view STATIC src/model.cpp src/script.cpp)
add_library(lapdeform::view ALIAS lapdeform_view)
target_include_directories(lapdeform_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lapdeform_view
  PUBLIC lapdeform::lapdeform lapdeform::options lapdeform::render
  PRIVATE lapdeform_warnings)

if(LAPDEFORM_BUILD_VIEWER AND LAPDEFORM_BUILD_APPS)
  find_package(glfw3 3.3 QUIET)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
  endif()
  if(glfw3_FOUND AND IMGUI_FOUND)
    add_library(lapdeform_view_window STATIC src/window.cpp)
    add_library(lapdeform::view_window ALIAS lapdeform_view_window)
    target_link_libraries(lapdeform_view_window
      PUBLIC lapdeform_view
      PRIVATE glfw PkgConfig::IMGUI OpenGL::OpenGL lapdeform_warnings)
  else()
    message(STATUS "GLFW or Dear ImGui not found: `lapdeform view` is skipped")
  endif()
endif()
