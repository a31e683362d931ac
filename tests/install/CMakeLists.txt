# The installed package and the .deb as a user meets them (issue 12): install into a temporary
# prefix, move it, build the example plugin and a C++ program against it with find_package(biped),
# run the installed program with the plugin; cpack's .deb unpacked and run. Label install (not run
# under ASan: tests/sanitizers/README.md).
add_test(NAME install:package_builds_plugin_and_program
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/package)
add_test(NAME install:deb_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/deb)
set_tests_properties(install:package_builds_plugin_and_program install:deb_package PROPERTIES LABELS install TIMEOUT 600)
# pip install --no-build-isolation . (setup.py) into a scratch prefix, reusing this build; needs the module.
if(TARGET biped_python)
  add_test(NAME install:pip_install
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pip_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/pip)
  set_tests_properties(install:pip_install PROPERTIES LABELS install TIMEOUT 600)
endif()
