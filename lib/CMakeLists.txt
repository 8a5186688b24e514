include(GNUInstallDirs)
add_library(lapdeform
  src/types.cpp
  src/mesh_io.cpp
  src/shapes.cpp
  src/laplacian.cpp
  src/strength_field.cpp
  src/transform.cpp
  src/solver.cpp
  src/deformation.cpp
  src/metrics.cpp
  src/selection.cpp
  src/names.cpp
  src/colormap.cpp
  src/validation.cpp
  src/bvh.cpp
  src/volumetric_graph.cpp
)
add_library(lapdeform::lapdeform ALIAS lapdeform)
target_include_directories(lapdeform PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lapdeform
  PUBLIC Eigen3::Eigen OpenMeshCore
  PRIVATE $<BUILD_INTERFACE:lapdeform_warnings>)
set_target_properties(lapdeform PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  POSITION_INDEPENDENT_CODE ON)

# Installation: headers, the library and a CMake package for find_package(lapdeform CONFIG).
include(CMakePackageConfigHelpers)
install(TARGETS lapdeform EXPORT lapdeformTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/lapdeform DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT lapdeformTargets NAMESPACE lapdeform::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lapdeform)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/lapdeformConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/lapdeformConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lapdeform)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/lapdeformConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/lapdeformConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/lapdeformConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lapdeform)
