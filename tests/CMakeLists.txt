find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
include(GoogleTest)

add_executable(lapdeform_tests
  laplacian_test.cpp
  arrays_test.cpp
  strength_field_test.cpp
  transform_test.cpp
  solver_test.cpp
  deformation_test.cpp
  metrics_test.cpp
  compare_test.cpp
  benchmark_test.cpp
  progress_test.cpp
  progress_printer_test.cpp
  selection_test.cpp
  mesh_io_test.cpp
  write_faults_test.cpp
  shapes_test.cpp
  driver_test.cpp
  bench_driver_test.cpp
  meshes_test.cpp
  names_test.cpp
  option_table_test.cpp
  batch_test.cpp
  readme_test.cpp
  colormap_test.cpp
  validation_test.cpp
  check_test.cpp
  shared_meshes_test.cpp
  bvh_test.cpp
  predicates_test.cpp
  volumetric_graph_test.cpp
  volumetric_deformation_test.cpp
  volume_constraint_test.cpp
  graph_driver_test.cpp
  cubic_test.cpp
  quadric_collapse_test.cpp
  curve_test.cpp
  curve_driver_test.cpp
  sel_driver_test.cpp
  errors_test.cpp
  report_test.cpp
  sparse_storage_test.cpp
)
target_link_libraries(lapdeform_tests PRIVATE lapdeform::lapdeform lapdeform::options lapdeform::batch lapdeform::report GTest::gtest_main nlohmann_json::nlohmann_json lapdeform_warnings)
# Some units below the public headers (lib/src/detail) have tests of their own.
target_include_directories(lapdeform_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
target_compile_definitions(lapdeform_tests PRIVATE
  LAPDEFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  $<$<TARGET_EXISTS:lapdeform_driver>:LAPDEFORM_DRIVER="$<TARGET_FILE:lapdeform_driver>">)
if(TARGET lapdeform_driver)
  add_dependencies(lapdeform_tests lapdeform_driver)
endif()
# The README test runs the documents' commands in a directory whose `build` is this build tree.
set_source_files_properties(readme_test.cpp PROPERTIES COMPILE_DEFINITIONS LAPDEFORM_BINARY_DIR="${PROJECT_BINARY_DIR}")
if(LAPDEFORM_WITH_CHOLMOD)  # a unit of the CHOLMOD back ends
  target_sources(lapdeform_tests PRIVATE cholmod_factor_test.cpp)
endif()
if(TARGET lapdeform_render)
  target_sources(lapdeform_tests PRIVATE render_test.cpp)
  target_link_libraries(lapdeform_tests PRIVATE lapdeform::render)
  if(TARGET lapdeform_view)
    target_sources(lapdeform_tests PRIVATE view_model_test.cpp view_script_test.cpp)
    target_link_libraries(lapdeform_tests PRIVATE lapdeform::view)
  endif()
  if(TARGET lapdeform_driver)
    get_target_property(viewer lapdeform_driver LAPDEFORM_VIEWER)
    if(viewer)
      target_sources(lapdeform_tests PRIVATE view_test.cpp)
    endif()
  endif()
endif()
# The driver's lines on stderr and what they rest on (outputs, the view of an edit): they link
# the driver's static library.
if(TARGET lapdeform_cli)
  target_sources(lapdeform_tests PRIVATE progress_log_test.cpp)
  target_link_libraries(lapdeform_tests PRIVATE lapdeform_cli)
endif()

# LAPDEFORM_MESHES names the directory of real test meshes (e.g. ../shared/meshes); tests that need
# one skip with a message when it is unset or the file is missing. Set at configure time it is
# baked into the tests; otherwise ctest passes on the variable from its own environment.
set(LAPDEFORM_MESHES "" CACHE PATH "Directory of the shared test meshes (default: from the environment)")
if(LAPDEFORM_MESHES)
  set(mesh_environment PROPERTIES ENVIRONMENT "LAPDEFORM_MESHES=${LAPDEFORM_MESHES}")
endif()
if(TARGET lapdeform_render)
  # Mesa's EGL and GLX drivers keep allocations past eglTerminate and exit, which LeakSanitizer
  # reports (with stacks it cannot unwind through the driver): the tests that load them run with
  # the leak check off. AddressSanitizer and UBSan still check them; the rest keep the leak check.
  set(gl_tests "Render.*:RenderDriver.*:Viewer.*")
  gtest_discover_tests(lapdeform_tests TEST_FILTER "-${gl_tests}" ${mesh_environment}
    DISCOVERY_TIMEOUT 60)
  gtest_discover_tests(lapdeform_tests TEST_FILTER "${gl_tests}"
    PROPERTIES ENVIRONMENT "LSAN_OPTIONS=detect_leaks=0" DISCOVERY_TIMEOUT 60)
else()
  gtest_discover_tests(lapdeform_tests ${mesh_environment} DISCOVERY_TIMEOUT 60)
endif()

# The README's library example, compiled in the build…
add_executable(example_bend_bar ${PROJECT_SOURCE_DIR}/examples/bend_bar.cpp)
target_link_libraries(example_bend_bar PRIVATE lapdeform::lapdeform lapdeform_warnings)

# …and built again by a project of its own against the installed package.
add_test(NAME install_and_consume
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(install_and_consume PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
