# A research project using an installed lapdeform: builds the README's library example.
cmake_minimum_required(VERSION 3.21)
project(lapdeform_consumer LANGUAGES CXX)
find_package(lapdeform CONFIG REQUIRED)
add_executable(bend_bar ${EXAMPLE_SOURCE})
target_compile_features(bend_bar PRIVATE cxx_std_17)
target_link_libraries(bend_bar PRIVATE lapdeform::lapdeform)
