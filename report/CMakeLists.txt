# lapdeform::report: the records and tables of the library's results as the front ends print
# them (the metrics, the swept volume, the options and the graph as JSON; a deformation's, a
# curve run's and a benchmark's records; the comparison table as Markdown, CSV and JSON; the mesh
# check's lines and record). Above lapdeform::options, whose spellings the records use; below the
# driver and the Python module. Included as <lapdeform/report/records.h>,
# <lapdeform/report/run_records.h>, <lapdeform/report/comparison.h> and
# <lapdeform/report/mesh_check.h>.
find_package(nlohmann_json 3 REQUIRED)
add_library(lapdeform_report STATIC
  src/records.cpp
  src/comparison.cpp
  src/mesh_check.cpp
  src/run_records.cpp
)
add_library(lapdeform::report ALIAS lapdeform_report)
target_include_directories(lapdeform_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lapdeform_report
  PUBLIC lapdeform::lapdeform lapdeform::options nlohmann_json::nlohmann_json
  PRIVATE lapdeform_warnings)
set_target_properties(lapdeform_report PROPERTIES POSITION_INDEPENDENT_CODE ON)
