cmake_minimum_required(VERSION 3.22)
project(lapdeform VERSION 0.1.0
  DESCRIPTION "Large mesh deformation with Laplacian coordinates"
  LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Alone, lapdeform builds Release with its driver, tests and benchmarks; as a subproject
# (add_subdirectory) it builds only the library and leaves the parent's build type alone.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LAPDEFORM_BUILD_APPS  "Build the lapdeform driver" ${PROJECT_IS_TOP_LEVEL})
option(LAPDEFORM_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(LAPDEFORM_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(LAPDEFORM_WERROR      "Treat the project's warnings as errors" OFF)
option(LAPDEFORM_BUILD_FUZZ  "Build the libFuzzer targets of fuzz/ (clang only)" OFF)
option(LAPDEFORM_BUILD_RENDER "Build lapdeform::render, offscreen pictures (when EGL, OpenGL, libpng and FreeType are found)" ON)
option(LAPDEFORM_BUILD_PYTHON "Build the Python module in build/python (pybind11, numpy; python/)" OFF)
option(LAPDEFORM_BUILD_VIEWER "Build `lapdeform view` (when GLFW, Dear ImGui and lapdeform::render are found)" ON)

# Warnings for the project's own targets only (never for dependencies' headers).
add_library(lapdeform_warnings INTERFACE)
target_compile_options(lapdeform_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${LAPDEFORM_WERROR}>:-Werror>)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)   # Debian's package ships no version file

add_subdirectory(lib)
if(LAPDEFORM_BUILD_RENDER)
  set(OpenGL_GL_PREFERENCE GLVND)
  find_package(OpenGL COMPONENTS OpenGL EGL)
  find_package(PNG)
  find_package(Freetype)
  if(OpenGL_OpenGL_FOUND AND OpenGL_EGL_FOUND AND PNG_FOUND AND FREETYPE_FOUND)
    add_subdirectory(render)
  else()
    message(STATUS "EGL, OpenGL, libpng or FreeType not found: lapdeform::render, `lapdeform render` and --picture are skipped")
  endif()
endif()
# The option table of the front ends that take options by name.
if(LAPDEFORM_BUILD_APPS OR LAPDEFORM_BUILD_TESTS OR LAPDEFORM_BUILD_PYTHON OR LAPDEFORM_BUILD_BENCH OR
   LAPDEFORM_BUILD_FUZZ)
  add_subdirectory(options)
endif()
# Batches of edits by the option table's spellings: the driver's `batch` and `lapdeform.batch`.
if(LAPDEFORM_BUILD_APPS OR LAPDEFORM_BUILD_TESTS OR LAPDEFORM_BUILD_PYTHON)
  add_subdirectory(batch)
endif()
# The records and tables of the library's results: the driver's reports and the Python dicts.
if(LAPDEFORM_BUILD_APPS OR LAPDEFORM_BUILD_TESTS OR LAPDEFORM_BUILD_PYTHON)
  add_subdirectory(report)
endif()
# The interactive viewer: its model and script (tests and fuzzers link them), and its window.
if(TARGET lapdeform_render AND (LAPDEFORM_BUILD_APPS OR LAPDEFORM_BUILD_TESTS OR LAPDEFORM_BUILD_FUZZ))
  add_subdirectory(view)
endif()
if(LAPDEFORM_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(LAPDEFORM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LAPDEFORM_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(LAPDEFORM_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(LAPDEFORM_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ is skipped")
  endif()
endif()
