# The Python module msp (docs/python.md): NumPy arrays in, NumPy arrays and dicts out, the CLI's
# options as keyword arguments, msp's exceptions as Python exceptions.
pybind11_add_module(msp_python MODULE msp_module.cpp py_convert.cpp py_mesh.cpp py_atlas.cpp py_fit.cpp)
set_target_properties(msp_python PROPERTIES OUTPUT_NAME msp LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(msp_python PRIVATE msp_cli_support msp_options)

# Tests (tests/python, unittest) and the example (examples/python) run this module with the
# interpreter it was built for.
set(_py_env "PYTHONDONTWRITEBYTECODE=1" "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "MSP_DATA_DIR=${PROJECT_SOURCE_DIR}/data" "MSP_BINARY=$<TARGET_FILE:msp>")
if(MSP_BUILD_TESTS)
  foreach(_t IN ITEMS mesh flow atlas hyperbolic fit)
    add_test(NAME python.${_t} COMMAND ${Python3_EXECUTABLE} -m unittest -v test_${_t}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tests/python)
    set_tests_properties(python.${_t} PROPERTIES LABELS python TIMEOUT 600 ENVIRONMENT "${_py_env}")
  endforeach()
endif()
if(MSP_BUILD_EXAMPLES)
  add_test(NAME example.python_atlas_and_fit COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/atlas_and_fit.py
           ${PROJECT_SOURCE_DIR}/data/torus.obj WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example.python_atlas_and_fit PROPERTIES LABELS example TIMEOUT 600 ENVIRONMENT "${_py_env}")
endif()
target_compile_definitions(msp_python PRIVATE MSP_VERSION="${PROJECT_VERSION}")
