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
  bench_command.cpp
  graph_command.cpp
  graph_options.cpp
)
set_target_properties(lapdeform_driver PROPERTIES OUTPUT_NAME lapdeform)
target_link_libraries(lapdeform_driver PRIVATE
  lapdeform::lapdeform CLI11::CLI11 nlohmann_json::nlohmann_json lapdeform_warnings)
install(TARGETS lapdeform_driver RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
