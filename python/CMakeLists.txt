# The Python module `lapdeform`: the pybind11 extension `_lapdeform` beside the pure-Python
# package in python/lapdeform. In the build tree the package is laid out in
# ${CMAKE_CURRENT_BINARY_DIR}/lapdeform, so PYTHONPATH=build/python imports it.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

pybind11_add_module(lapdeform_python MODULE src/module.cpp src/convert.cpp src/curve.cpp)
set_target_properties(lapdeform_python PROPERTIES
  OUTPUT_NAME _lapdeform
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/lapdeform)
target_link_libraries(lapdeform_python PRIVATE lapdeform::lapdeform lapdeform::options lapdeform::batch lapdeform::report lapdeform_warnings)

set(python_sources __init__.py _batch.py py.typed)
foreach(file IN LISTS python_sources)
  configure_file(lapdeform/${file} ${CMAKE_CURRENT_BINARY_DIR}/lapdeform/${file} COPYONLY)
endforeach()

# The type stub: written from the option table by the module just built (scripts/python_stub.py).
set(stub ${CMAKE_CURRENT_BINARY_DIR}/lapdeform/_lapdeform.pyi)
add_custom_command(TARGET lapdeform_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}
          ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/python_stub.py ${stub}
  VERBATIM)

# pip's build (setup.py) installs the package into the wheel's root.
if(LAPDEFORM_PYTHON_INSTALL_DIR)
  install(TARGETS lapdeform_python LIBRARY DESTINATION ${LAPDEFORM_PYTHON_INSTALL_DIR}/lapdeform COMPONENT python)
  foreach(file IN LISTS python_sources)
    install(FILES lapdeform/${file} DESTINATION ${LAPDEFORM_PYTHON_INSTALL_DIR}/lapdeform COMPONENT python)
  endforeach()
  install(FILES ${stub} DESTINATION ${LAPDEFORM_PYTHON_INSTALL_DIR}/lapdeform COMPONENT python)
endif()
