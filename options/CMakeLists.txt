# lapdeform::options: the option table and the names of the library's enums, declared once for
# every front end that takes options by name (the driver, the Python module, the benchmarks).
# With the edit's own words (edit_table.h). Above lapdeform::lapdeform, below them; included as
# <lapdeform/options/option_table.h>, <lapdeform/options/edit_table.h> and <lapdeform/options/names.h>.
add_library(lapdeform_options STATIC
  src/names.cpp
  src/option_table.cpp
  src/edit_table.cpp
)
add_library(lapdeform::options ALIAS lapdeform_options)
target_include_directories(lapdeform_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lapdeform_options
  PUBLIC lapdeform::lapdeform
  PRIVATE lapdeform_warnings)
set_target_properties(lapdeform_options PROPERTIES POSITION_INDEPENDENT_CODE ON)
