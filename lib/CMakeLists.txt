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
  src/volumetric_graph_shell.cpp
  src/detail/cubic.cpp
  src/detail/signed_volume.cpp
  src/detail/multifrontal_lu.cpp
  src/detail/sparse_symbolic.cpp
)
add_library(lapdeform::lapdeform ALIAS lapdeform)
target_include_directories(lapdeform PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Threads: a session's setup runs its independent steps on a second thread (deformation.cpp).
find_package(Threads REQUIRED)
target_link_libraries(lapdeform
  PUBLIC Eigen3::Eigen OpenMeshCore
  PRIVATE $<BUILD_INTERFACE:lapdeform_warnings> Threads::Threads OpenMeshTools)
# CHOLMOD (SuiteSparse) back ends of the solver module: optional. Its supernodal module is GPL:
# a lapdeform built with it is distributed under the GPL's terms (see solver.h).
find_path(CHOLMOD_INCLUDE_DIR suitesparse/cholmod.h)
find_library(CHOLMOD_LIBRARY cholmod)
if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY)
  set(cholmod_found ON)
else()
  set(cholmod_found OFF)
endif()
option(LAPDEFORM_WITH_CHOLMOD "Build the CHOLMOD solver back ends (libsuitesparse-dev; GPL)" ${cholmod_found})
if(LAPDEFORM_WITH_CHOLMOD)
  if(NOT cholmod_found)
    message(FATAL_ERROR "LAPDEFORM_WITH_CHOLMOD is ON but CHOLMOD was not found (libsuitesparse-dev)")
  endif()
  target_sources(lapdeform PRIVATE src/detail/cholmod_factor.cpp src/detail/prefault.cpp)
  target_include_directories(lapdeform SYSTEM PRIVATE ${CHOLMOD_INCLUDE_DIR})
  # A full path, so the installed package links it too (the static library needs it).
  target_link_libraries(lapdeform PRIVATE ${CHOLMOD_LIBRARY})
  # libgomp, the OpenMP runtime CHOLMOD runs on, whatever the compiler's own: its loops are kept
  # on the calling thread through it (src/detail/cholmod_factor.cpp).
  find_library(GOMP_LIBRARY NAMES libgomp.so.1)  # not "gomp": LLVM ships a libgomp.so that is its libomp
  if(NOT GOMP_LIBRARY)
    message(FATAL_ERROR "LAPDEFORM_WITH_CHOLMOD needs libgomp, the OpenMP runtime CHOLMOD runs on "
                        "(libgomp1); or configure with -DLAPDEFORM_WITH_CHOLMOD=OFF")
  endif()
  target_link_libraries(lapdeform PRIVATE ${GOMP_LIBRARY})
  message(STATUS "lapdeform: CHOLMOD solver back ends on (${CHOLMOD_LIBRARY})")
else()
  message(STATUS "lapdeform: CHOLMOD not found or off: Eigen's solvers only")
endif()
target_compile_definitions(lapdeform PRIVATE LAPDEFORM_HAS_CHOLMOD=$<BOOL:${LAPDEFORM_WITH_CHOLMOD}>)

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
