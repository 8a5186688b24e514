find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# What the subcommands share (option values, the edit, all-or-nothing outputs, the graph's
# options): one static library that the driver and the unit tests link.
add_library(lapdeform_cli STATIC
  edit.cpp
  graph_options.cpp
  output.cpp
  progress_log.cpp
  edit_view.cpp
)
target_include_directories(lapdeform_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lapdeform_cli
  PUBLIC lapdeform::lapdeform lapdeform::options lapdeform::report CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE lapdeform_warnings)

add_executable(lapdeform_driver
  main.cpp
  deform_command.cpp
  curve_command.cpp
  compare_command.cpp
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
# The interactive viewer (view/), when its window was built.
if(TARGET lapdeform_view_window)
  target_sources(lapdeform_driver PRIVATE view_command.cpp)
  target_link_libraries(lapdeform_driver PRIVATE lapdeform::view_window)
  set_property(TARGET lapdeform_driver PROPERTY LAPDEFORM_VIEWER ON)
else()
  target_sources(lapdeform_driver PRIVATE view_unavailable.cpp)
endif()
set_target_properties(lapdeform_driver PROPERTIES OUTPUT_NAME lapdeform)
target_link_libraries(lapdeform_driver PRIVATE lapdeform_cli lapdeform::batch lapdeform_warnings)
install(TARGETS lapdeform_driver RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
