# Batches of edits from a JSON Lines manifest (batch.h): above lapdeform::options, whose spellings
# a manifest uses; below the driver's `batch` command and the Python module's `lapdeform.batch`.
# Included as <lapdeform/batch.h>.
find_package(nlohmann_json 3 REQUIRED)
add_library(lapdeform_batch STATIC src/batch.cpp)
add_library(lapdeform::batch ALIAS lapdeform_batch)
target_include_directories(lapdeform_batch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lapdeform_batch
  PUBLIC lapdeform::lapdeform lapdeform::options nlohmann_json::nlohmann_json
  PRIVATE lapdeform_warnings)
set_target_properties(lapdeform_batch PROPERTIES POSITION_INDEPENDENT_CODE ON)
