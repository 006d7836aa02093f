# The Python package rkse: python/rkse/__init__.py and the extension rkse._rkse (rkse_py.cpp,
# pybind11), built into build/python/rkse (PYTHONPATH=build/python) and installed into
# <prefix>/${RKSE_PYTHON_INSTALL_DIR}/rkse. Debian's pybind11, numpy and pytest belong to
# /usr/bin/python3, which is named here: the `python3` first on PATH may be another build.
# Without pybind11 or the interpreter's headers the module is skipped with a notice (and the
# ctest python_bindings says so) rather than failing the configuration.
set(RKSE_PYTHON /usr/bin/python3 CACHE FILEPATH "The interpreter the Python module is built for and tested with")
set(RKSE_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
  "Where cmake --install puts the package rkse, relative to the prefix (Debian's layout for /usr/bin/python3)")
set(Python_EXECUTABLE ${RKSE_PYTHON})
find_package(Python 3.11 COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "Python module: SKIPPED (needs ${RKSE_PYTHON} >= 3.11, python3-dev and pybind11-dev; scripts/install-deps.sh installs them)")
  return()
endif()
message(STATUS "Python module: for ${Python_EXECUTABLE} ${Python_VERSION}, pybind11 ${pybind11_VERSION}")

pybind11_add_module(rkse_py MODULE NO_EXTRAS rkse_py.cpp)
set_target_properties(rkse_py PROPERTIES OUTPUT_NAME _rkse LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/rkse)
target_link_libraries(rkse_py PRIVATE rkse_tools rkse_sim rkse_estimators rkse::design tomlplusplus::tomlplusplus rkse_warnings)
# The static libraries linked into the extension must be position independent.
set_target_properties(rkse_design rkse_common rkse_io rkse_sim rkse_estimators rkse_tools PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Copied at configure time; an edit of __init__.py re-runs the configuration (a POST_BUILD copy
# would miss an edit that does not rebuild the extension).
configure_file(rkse/__init__.py ${CMAKE_BINARY_DIR}/python/rkse/__init__.py COPYONLY)
install(TARGETS rkse_py LIBRARY DESTINATION ${RKSE_PYTHON_INSTALL_DIR}/rkse)
install(FILES rkse/__init__.py DESTINATION ${RKSE_PYTHON_INSTALL_DIR}/rkse)
