# The driver's option table and its spellings of the library's enums: above lapdeform::lapdeform,
# below the driver (and any other front end that takes the same options by name), with the edit's
# own words (edit_table.h). Included as <options/option_table.h>, <options/edit_table.h> and
# <options/names.h>.
add_library(lapdeform_options STATIC
  names.cpp
  option_table.cpp
  edit_table.cpp
)
add_library(lapdeform::options ALIAS lapdeform_options)
target_include_directories(lapdeform_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(lapdeform_options
  PUBLIC lapdeform::lapdeform
  PRIVATE lapdeform_warnings)
set_target_properties(lapdeform_options PROPERTIES POSITION_INDEPENDENT_CODE ON)
