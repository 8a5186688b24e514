find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_executable(lapdeform_driver
  main.cpp
  arguments.cpp
  deform_command.cpp
  compare_command.cpp
  field_command.cpp
  report.cpp
  output.cpp
  edit.cpp
  generate_command.cpp
  check_command.cpp
)
# Pictures when lapdeform::render was built; otherwise the same functions fail with one line.
if(TARGET lapdeform_render)
  target_sources(lapdeform_driver PRIVATE picture.cpp render_command.cpp)
  target_link_libraries(lapdeform_driver PRIVATE lapdeform::render)
else()
  target_sources(lapdeform_driver PRIVATE picture_unavailable.cpp)
endif()
set_target_properties(lapdeform_driver PROPERTIES OUTPUT_NAME lapdeform)
target_link_libraries(lapdeform_driver PRIVATE
  lapdeform::lapdeform CLI11::CLI11 nlohmann_json::nlohmann_json lapdeform_warnings)
install(TARGETS lapdeform_driver RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
