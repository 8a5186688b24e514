find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_executable(lapdeform_driver
  main.cpp
  arguments.cpp
  deform_command.cpp
  curve_command.cpp
  compare_command.cpp
  field_command.cpp
  report.cpp
  output.cpp
  edit.cpp
  generate_command.cpp
  check_command.cpp
  bench_command.cpp
  graph_command.cpp
  graph_options.cpp
)
# Pictures when lapdeform::render was built; otherwise the same functions fail with one line.
if(TARGET lapdeform_render)
  target_sources(lapdeform_driver PRIVATE picture.cpp render_command.cpp)
  target_link_libraries(lapdeform_driver PRIVATE lapdeform::render)
else()
  target_sources(lapdeform_driver PRIVATE picture_unavailable.cpp)
endif()
# The interactive viewer, when GLFW and Dear ImGui (with its GLFW and OpenGL 3 backends, as
# Debian's libimgui-dev builds them) are found; it draws through lapdeform::render.
if(LAPDEFORM_BUILD_VIEWER AND TARGET lapdeform_render)
  find_package(glfw3 3.3 QUIET)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
  endif()
endif()
if(TARGET lapdeform_render AND glfw3_FOUND AND IMGUI_FOUND)
  target_sources(lapdeform_driver PRIVATE view_command.cpp)
  target_link_libraries(lapdeform_driver PRIVATE glfw PkgConfig::IMGUI OpenGL::OpenGL)
  set_property(TARGET lapdeform_driver PROPERTY LAPDEFORM_VIEWER ON)
else()
  target_sources(lapdeform_driver PRIVATE view_unavailable.cpp)
  if(LAPDEFORM_BUILD_VIEWER)
    message(STATUS "GLFW, Dear ImGui or lapdeform::render not found: `lapdeform view` is skipped")
  endif()
endif()
set_target_properties(lapdeform_driver PROPERTIES OUTPUT_NAME lapdeform)
target_link_libraries(lapdeform_driver PRIVATE
  lapdeform::lapdeform CLI11::CLI11 nlohmann_json::nlohmann_json lapdeform_warnings)
install(TARGETS lapdeform_driver RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
