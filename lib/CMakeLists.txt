include(GNUInstallDirs)
add_library(lapdeform
  src/errors.cpp
  src/types.cpp
  src/arrays.cpp
  src/io/atomic_file.cpp
  src/io/faces.cpp
  src/io/graph_obj.cpp
  src/io/mesh_io.cpp
  src/io/obj.cpp
  src/io/off.cpp
  src/io/output.cpp
  src/io/outputs.cpp
  src/io/ply.cpp
  src/io/stl.cpp
  src/io/text.cpp
  src/shapes.cpp
  src/laplacian.cpp
  src/strength_field.cpp
  src/transform.cpp
  src/camera.cpp
  src/progress.cpp
  src/progress_printer.cpp
  src/timing.cpp
  src/solver.cpp
  src/deformation.cpp
  src/deformation_options.cpp
  src/metrics.cpp
  src/compare.cpp
  src/benchmark.cpp
  src/selection.cpp
  src/colormap.cpp
  src/validation.cpp
  src/predicates.cpp
  src/bvh.cpp
  src/volumetric_graph.cpp
  src/volumetric_graph_shell.cpp
  src/curve.cpp
  src/curve_target.cpp
  src/curve_deformer.cpp
  src/detail/constrained_system.cpp
  src/detail/cubic.cpp
  src/detail/gram_matrix.cpp
  src/detail/huge_pages.cpp
  src/detail/quadric_collapse.cpp
  src/detail/rotation_refinement.cpp
  src/detail/shortest_paths.cpp
  src/detail/signed_volume.cpp
  src/detail/volume_constraint.cpp
)
add_library(lapdeform::lapdeform ALIAS lapdeform)
target_include_directories(lapdeform PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Threads: a session's setup runs its independent steps on a second thread (deformation.cpp).
find_package(Threads REQUIRED)
# nanoflann (libnanoflann-dev): the k-d tree behind PointTree (bvh.cpp). Header-only and kept
# out of the public headers, so neither the installed package nor its users need it.
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp)
if(NOT NANOFLANN_INCLUDE_DIR)
  message(FATAL_ERROR "nanoflann.hpp not found: install libnanoflann-dev (scripts/install-deps)")
endif()
target_include_directories(lapdeform SYSTEM PRIVATE ${NANOFLANN_INCLUDE_DIR})
target_link_libraries(lapdeform
  PUBLIC Eigen3::Eigen OpenMeshCore
  PRIVATE $<BUILD_INTERFACE:lapdeform_warnings> Threads::Threads)
# SuiteSparse back ends of the solver module, CHOLMOD's Cholesky and UMFPACK's LU: optional.
# CHOLMOD's supernodal module and UMFPACK are GPL: a lapdeform built with them is distributed
# under the GPL's terms (see solver.h).
find_path(CHOLMOD_INCLUDE_DIR suitesparse/cholmod.h)
find_library(CHOLMOD_LIBRARY cholmod)
find_path(UMFPACK_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse)  # as Eigen's UmfPackSupport includes it
find_library(UMFPACK_LIBRARY umfpack)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig)  # its allocator is set (cholmod_factor.cpp)
if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY AND UMFPACK_INCLUDE_DIR AND UMFPACK_LIBRARY AND SUITESPARSECONFIG_LIBRARY)
  set(cholmod_found ON)
else()
  set(cholmod_found OFF)
endif()
option(LAPDEFORM_WITH_CHOLMOD "Build the SuiteSparse solver back ends, CHOLMOD and UMFPACK (libsuitesparse-dev; GPL)" ${cholmod_found})
if(LAPDEFORM_WITH_CHOLMOD)
  if(NOT cholmod_found)
    message(FATAL_ERROR "LAPDEFORM_WITH_CHOLMOD is ON but CHOLMOD or UMFPACK was not found (libsuitesparse-dev)")
  endif()
  target_sources(lapdeform PRIVATE src/detail/cholmod_factor.cpp)
  target_include_directories(lapdeform SYSTEM PRIVATE ${CHOLMOD_INCLUDE_DIR} ${UMFPACK_INCLUDE_DIR})
  # Full paths, so the installed package links them too (the static library needs them).
  target_link_libraries(lapdeform PRIVATE ${UMFPACK_LIBRARY} ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
  # libgomp, the OpenMP runtime CHOLMOD runs on, whatever the compiler's own: its loops are kept
  # on the calling thread through it (src/detail/cholmod_factor.cpp).
  find_library(GOMP_LIBRARY NAMES libgomp.so.1)  # not "gomp": LLVM ships a libgomp.so that is its libomp
  if(NOT GOMP_LIBRARY)
    message(FATAL_ERROR "LAPDEFORM_WITH_CHOLMOD needs libgomp, the OpenMP runtime CHOLMOD runs on "
                        "(libgomp1); or configure with -DLAPDEFORM_WITH_CHOLMOD=OFF")
  endif()
  target_link_libraries(lapdeform PRIVATE ${GOMP_LIBRARY})
  message(STATUS "lapdeform: SuiteSparse solver back ends on (${CHOLMOD_LIBRARY}, ${UMFPACK_LIBRARY})")
else()
  message(STATUS "lapdeform: SuiteSparse not found or off: Eigen's solvers only")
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
