# Tests of the control laws, the SRWNN, the registry and the plugins (issue 4).
biped_test(test_controllers
  test_srwnn.cpp
  test_adaptation.cpp
  test_control_laws.cpp
  test_controller_registry.cpp
  test_plugins.cpp
  test_torque_filter.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
)
target_link_libraries(test_controllers PRIVATE biped_controllers)

# Defective plugins, one per way a load can fail; each is a module like a real plugin.
set(broken_plugins missing_abi missing_register wrong_abi older_abi throws duplicate registers_twice registers_nothing
    crashes_on_load aborts exits_on_load hangs)
foreach(broken ${broken_plugins})
  add_library(plugin_${broken} MODULE plugins/${broken}.cpp)
  set_target_properties(plugin_${broken} PROPERTIES PREFIX "")
  target_include_directories(plugin_${broken} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(plugin_${broken} PRIVATE Eigen3::Eigen)
  string(TOUPPER ${broken} upper)
  target_compile_definitions(test_controllers PRIVATE PLUGIN_${upper}_PATH="$<TARGET_FILE:plugin_${broken}>")
  add_dependencies(test_controllers plugin_${broken})
endforeach()
# Another layout of Eigen's fixed-size storage than the program's: a real ABI mismatch.
target_compile_definitions(plugin_wrong_abi PRIVATE EIGEN_MAX_STATIC_ALIGN_BYTES=32)
target_compile_definitions(test_controllers PRIVATE
  EXAMPLE_PD_PLUGIN_PATH="$<TARGET_FILE:example_pd>"
  NOT_A_LIBRARY_PATH="${CMAKE_CURRENT_SOURCE_DIR}/plugins/not_a_library.so")
add_dependencies(test_controllers example_pd)

# The example plugin built out of tree against the installed package: tests/install/.
