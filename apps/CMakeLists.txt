find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# What the subcommands share (option values and records, the edit, all-or-nothing outputs, the
# metrics' columns, the graph's options): one static library that the driver, the viewer's model
# and the unit tests link.
add_library(lapdeform_cli STATIC
  arguments.cpp
  edit.cpp
  graph_options.cpp
  output.cpp
  progress_log.cpp
  edit_view.cpp
  report.cpp
)
target_include_directories(lapdeform_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lapdeform_cli
  PUBLIC lapdeform::lapdeform lapdeform::options CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE lapdeform_warnings)

add_executable(lapdeform_driver
  main.cpp
  deform_command.cpp
  curve_command.cpp
  compare_command.cpp
  compare_table.cpp
  field_command.cpp
  generate_command.cpp
  check_command.cpp
  batch_command.cpp
  bench_command.cpp
  graph_command.cpp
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
# The viewer's model and script language need no window: the unit tests link them too.
if(TARGET lapdeform_render)
  add_library(lapdeform_view_model STATIC view/view_model.cpp view/view_script.cpp)
  target_link_libraries(lapdeform_view_model
    PUBLIC lapdeform_cli lapdeform::render
    PRIVATE lapdeform_warnings)
endif()
if(TARGET lapdeform_render AND glfw3_FOUND AND IMGUI_FOUND)
  target_sources(lapdeform_driver PRIVATE view_command.cpp view/view_window.cpp)
  target_link_libraries(lapdeform_driver PRIVATE lapdeform_view_model glfw PkgConfig::IMGUI OpenGL::OpenGL)
  set_property(TARGET lapdeform_driver PROPERTY LAPDEFORM_VIEWER ON)
else()
  target_sources(lapdeform_driver PRIVATE view_unavailable.cpp)
  if(LAPDEFORM_BUILD_VIEWER)
    message(STATUS "GLFW, Dear ImGui or lapdeform::render not found: `lapdeform view` is skipped")
  endif()
endif()
set_target_properties(lapdeform_driver PROPERTIES OUTPUT_NAME lapdeform)
target_link_libraries(lapdeform_driver PRIVATE lapdeform_cli lapdeform::batch lapdeform_warnings)
install(TARGETS lapdeform_driver RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
