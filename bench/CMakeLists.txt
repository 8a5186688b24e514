add_executable(lapdeform_bench deform_bench.cpp)
target_link_libraries(lapdeform_bench PRIVATE lapdeform::lapdeform benchmark::benchmark lapdeform_warnings)
