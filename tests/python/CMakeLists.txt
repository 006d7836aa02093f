# The Python package against the build tree (PYTHONPATH=build/python), one ctest per pytest file,
# with Debian's /usr/bin/python3 (RKSE_PYTHON). Without the module (pybind11 missing) a single
# test python_bindings reports itself skipped. The asan preset does not build the module (an
# instrumented extension cannot be loaded into an uninstrumented interpreter).
if(NOT RKSE_BUILD_PYTHON)
  return()
endif()
if(NOT TARGET rkse_py)
  add_test(NAME python_bindings COMMAND sh -c "echo 'Python module not built (pybind11-dev / python3-dev missing): skipped'; exit 77")
  set_tests_properties(python_bindings PROPERTIES SKIP_RETURN_CODE 77 LABELS python)
  return()
endif()
file(GLOB RKSE_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(file ${RKSE_PYTHON_TESTS})
  get_filename_component(name ${file} NAME_WE)
  string(REGEX REPLACE "^test_" "python_" name ${name})
  add_test(NAME ${name} COMMAND ${RKSE_PYTHON} -m pytest -q -p no:cacheprovider ${file}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES LABELS python ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;RKSE_CLI=$<TARGET_FILE:rkse>;RKSE_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
endforeach()
