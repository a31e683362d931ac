# The Python module's tests (pytest, label python; docs/python.md): one ctest per file, run with
# the interpreter the module is built for, importing it from the build tree. BIPED_EXECUTABLE:
# the command line whose outputs the module must reproduce; BIPED_EXAMPLE_PD_PLUGIN: the example
# controller plugin; BIPED_CRASHING_PLUGIN: one whose load-time code dies of SIGSEGV.
if(NOT TARGET biped_python)
  return()
endif()
set(biped_python_test_environment
  "PYTHONPATH=${BIPED_PYTHON_MODULE_DIR}"
  "BIPED_EXECUTABLE=$<TARGET_FILE:biped>"
  "BIPED_EXAMPLE_PD_PLUGIN=$<TARGET_FILE:example_pd>"
  "BIPED_CRASHING_PLUGIN=$<TARGET_FILE:plugin_crashes_on_load>"
  "BIPED_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "PYTHONDONTWRITEBYTECODE=1")
foreach(test_file test_robot test_gait test_simulate test_sweep test_controllers test_batch test_stubs test_import)
  add_test(NAME python:${test_file}
    COMMAND ${BIPED_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/${test_file}.py
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python:${test_file} PROPERTIES LABELS "python" TIMEOUT 120
    ENVIRONMENT "${biped_python_test_environment}")
endforeach()
# The example of docs/python.md, on a short horizon, so that it cannot rot.
add_test(NAME python:example
  COMMAND ${BIPED_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/docs/python_example.py
          --duration 0.05 --out ${CMAKE_CURRENT_BINARY_DIR}/python_example.png)
set_tests_properties(python:example PROPERTIES LABELS "python" TIMEOUT 120
  ENVIRONMENT "${biped_python_test_environment}")
