add_executable(lapdeform_bench deform_bench.cpp)
target_link_libraries(lapdeform_bench PRIVATE lapdeform::lapdeform benchmark::benchmark lapdeform_warnings)

# lapdeform beside CGAL's Surface_mesh_deformation. CGAL is GPL: only this program links it, and
# only when it is installed (Debian: libcgal-dev); nothing else needs it.
find_package(CGAL QUIET)
if(CGAL_FOUND)
  include(CGAL_Eigen3_support)
endif()
if(CGAL_FOUND AND TARGET CGAL::Eigen3_support)
  add_executable(lapdeform_cgal_compare cgal_compare.cpp)
  target_link_libraries(lapdeform_cgal_compare PRIVATE
    lapdeform::lapdeform lapdeform::options CGAL::CGAL CGAL::Eigen3_support lapdeform_warnings)
else()
  message(STATUS "CGAL not found: bench/cgal_compare.cpp is skipped")
endif()
