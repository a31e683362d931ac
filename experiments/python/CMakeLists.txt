# The Python module `biped` (docs/python.md): a pybind11 front end to the same libraries as the
# `biped` command line (experiments/cli/): robots and their dynamics, gaits, scenario runs, sweep
# results, as numpy arrays and dicts. Built into ${CMAKE_BINARY_DIR}/python/ (the tests import it
# from there) and installed to <prefix>/lib/python3/dist-packages (component python, below).
#
# Debian's /usr/bin/python3 (with python3-numpy, python3-pytest) is the interpreter; a `python3`
# earlier on the PATH (pyenv) is another one without them.
set(BIPED_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 the module is built for and its tests run with")
if(DEFINED BIPED_PYTHON AND NOT BIPED_PYTHON)
  message(STATUS "Python module not built (BIPED_PYTHON is OFF)")
  return()
endif()
set(PYTHON_EXECUTABLE ${BIPED_PYTHON_EXECUTABLE} CACHE FILEPATH "Python for pybind11 (BIPED_PYTHON_EXECUTABLE)")
find_package(pybind11 CONFIG QUIET)
# On by default when pybind11 is found, but in the sanitizer and fuzz builds: an instrumented
# module loads into Python only with the sanitizer runtime preloaded.
if(pybind11_FOUND AND NOT BIPED_SANITIZE AND NOT BIPED_FUZZ)
  set(biped_python_default ON)
else()
  set(biped_python_default OFF)
endif()
option(BIPED_PYTHON "Build the Python module (experiments/python, needs pybind11-dev and python3-dev)" ${biped_python_default})
if(BIPED_PYTHON AND NOT pybind11_FOUND)
  message(FATAL_ERROR "BIPED_PYTHON is ON but pybind11 was not found (apt-get install pybind11-dev python3-dev)")
endif()
if(NOT BIPED_PYTHON)
  if(NOT pybind11_FOUND)
    message(STATUS "Python module not built: pybind11 not found (scripts/install-deps.sh installs pybind11-dev python3-dev)")
  else()
    message(STATUS "Python module not built in a sanitizer or fuzz build (-DBIPED_PYTHON=ON builds it)")
  endif()
  return()
endif()

# The project's libraries are static; linked into a shared module they must be position independent.
# -fno-semantic-interposition keeps GCC inlining and optimizing within each library as without
# -fPIC (the executables link the same libraries; nothing interposes their functions).
set(biped_python_libraries biped_model biped_import biped_gaits biped_controllers biped_engine biped_experiments)
set_target_properties(${biped_python_libraries} PROPERTIES POSITION_INDEPENDENT_CODE ON)
foreach(library ${biped_python_libraries})
  target_compile_options(${library} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
endforeach()

# Target biped_python (the executable is `biped`), file biped.cpython-*.so: `import biped`.
# NO_EXTRAS: no link-time optimization of the one file (slow to link, nothing to gain against the
# static libraries) and no stripping.
pybind11_add_module(biped_python NO_EXTRAS biped_module.cpp python_conversions.cpp python_robot.cpp python_gaits.cpp
  python_runs.cpp python_sweeps.cpp python_simulation.cpp python_batch.cpp)
target_link_libraries(biped_python PRIVATE biped_experiments biped_import)
target_compile_definitions(biped_python PRIVATE BIPED_VERSION="${PROJECT_VERSION}" BIPED_LICENSE="${BIPED_LICENSE}")
set_target_properties(biped_python PROPERTIES
  OUTPUT_NAME biped
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
set(BIPED_PYTHON_MODULE_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "where `import biped` finds the built module")

# Installed as <prefix>/lib/python3/dist-packages/biped.cpython-*.so: Debian's folder for Python 3
# modules (on sys.path for the prefix /usr, the .deb's). Literally lib/, not CMAKE_INSTALL_LIBDIR,
# which is lib/x86_64-linux-gnu for the prefix /usr, a folder Python does not search (and one level
# too deep for the data lookup, biped/support/data_directory.hpp).
set(BIPED_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING "where the Python module is installed, relative to the prefix")
install(TARGETS biped_python LIBRARY DESTINATION ${BIPED_PYTHON_INSTALL_DIR} COMPONENT python)
# The type stubs beside the module, in the build tree (copied when they change) and installed.
configure_file(biped.pyi ${CMAKE_BINARY_DIR}/python/biped.pyi COPYONLY)
install(FILES biped.pyi DESTINATION ${BIPED_PYTHON_INSTALL_DIR} COMPONENT python)
