# lapdeform::render: offscreen pictures through OpenGL on EGL (headless) and libpng.
add_library(lapdeform_render
  src/scene.cpp
  src/renderer.cpp
  src/overlay.cpp
  src/png_io.cpp
)
add_library(lapdeform::render ALIAS lapdeform_render)
target_include_directories(lapdeform_render PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lapdeform_render
  PUBLIC lapdeform::lapdeform
  PRIVATE OpenGL::OpenGL OpenGL::EGL PNG::PNG $<BUILD_INTERFACE:lapdeform_warnings>)
set_target_properties(lapdeform_render PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  POSITION_INDEPENDENT_CODE ON)
