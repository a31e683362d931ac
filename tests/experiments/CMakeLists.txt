biped_test(test_experiments test_closed_loop.cpp)
target_link_libraries(test_experiments PRIVATE biped_experiments)

# Sweeps (issue 5): the engine as a library, and the `biped sweep` executable as a child process.
biped_test(test_sweep test_sweep.cpp test_sweep_cli.cpp)
target_link_libraries(test_sweep PRIVATE biped_experiments)
target_compile_definitions(test_sweep PRIVATE BIPED_EXECUTABLE="$<TARGET_FILE:biped>")
add_dependencies(test_sweep biped)
