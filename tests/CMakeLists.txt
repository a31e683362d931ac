# Unit and integration tests (Catch2 v2 under ctest), one folder per room of the project.
find_package(Catch2 REQUIRED)
include(Catch)

add_library(test_main OBJECT catch_main.cpp)
target_link_libraries(test_main PUBLIC Catch2::Catch2)

function(biped_test name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:test_main>)
  target_link_libraries(${name} PRIVATE Catch2::Catch2 biped_model nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE BIPED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  # --warn NoTests: a test name that matches nothing (a name with ";" is split into two by the
  # discovery) fails instead of passing with no test run.
  catch_discover_tests(${name} TEST_PREFIX "${name}:" EXTRA_ARGS --warn NoTests)
endfunction()

biped_test(test_biped
  biped/test_robot_description.cpp
  biped/test_chain_geometry.cpp
  biped/test_fixed_cholesky.cpp
  biped/test_symbolic_dynamics.cpp
  biped/test_energy.cpp
  biped/test_actual_plant.cpp
  biped/test_impact_map.cpp
  biped/test_closed_form_plant.cpp
  biped/test_mass_rate_term.cpp
  biped/test_random_tree.cpp
  biped/test_generic_scalar_dynamics.cpp
  biped/test_rotor_inertia.cpp
  biped/test_elf_check.cpp
  biped/test_number_text.cpp
  biped/test_time_expression.cpp
  biped/test_toml_reader.cpp
  biped/test_name_suggestion.cpp
  biped/test_data_files.cpp
  biped/test_atomic_file.cpp
  biped/test_directory_lock.cpp
  support/allocation_counter.cpp
)

# Benchmarks: built with the project, run by scripts/bench.sh, never by ctest (no timed tests).
if(BIPED_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_dynamics benchmarks/bench_dynamics.cpp)
  target_link_libraries(bench_dynamics PRIVATE biped_model benchmark::benchmark)
  add_executable(bench_closed_loop benchmarks/bench_closed_loop.cpp)
  target_link_libraries(bench_closed_loop PRIVATE biped_experiments benchmark::benchmark)
  # The engine's loop against a direct loop on its kernels and a MuJoCo loop (issue 24 item 1).
  add_executable(bench_reference_loops benchmarks/bench_reference_loops.cpp)
  target_include_directories(bench_reference_loops SYSTEM PRIVATE ${BIPED_MUJOCO_INCLUDE_DIR})
  target_link_libraries(bench_reference_loops PRIVATE biped_experiments benchmark::benchmark ${BIPED_MUJOCO_LIBRARY})
  add_executable(bench_gait_optimize benchmarks/bench_gait_optimize.cpp)
  target_link_libraries(bench_gait_optimize PRIVATE biped_gaits benchmark::benchmark)
  target_compile_definitions(bench_gait_optimize PRIVATE BIPED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

add_subdirectory(gaits)
add_subdirectory(controllers)
add_subdirectory(experiments)
add_subdirectory(fuzz)
add_subdirectory(python)
add_subdirectory(install)

# Results baseline (refactor guard): the results of `biped reproduce` (paper and walking scenarios)
# and of the shipped sweeps (both robots' walks and the observer study included), compared to a
# relative 1e-12 with the values recorded from commit 4909875 in tests/fixtures/baseline/
# (tests/baseline/record_baseline.py; what is compared and what is left out:
# tests/baseline/baseline_common.py). paper_1000.toml is compared on its shard 1/4 (251 of 1002 runs).
add_test(NAME baseline:nine_link_results_unchanged
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/baseline/compare_baseline.py --biped $<TARGET_FILE:biped>
          --source-dir ${PROJECT_SOURCE_DIR} --fixtures ${PROJECT_SOURCE_DIR}/tests/fixtures/baseline)
set_tests_properties(baseline:nine_link_results_unchanged PROPERTIES LABELS "baseline" TIMEOUT 600)

# The house rules of docs/architecture.md, on the sources (tests/architecture/check_architecture.py):
# no function over 120 lines in biped/, gaits/, controllers/, experiments/engine/; the command line
# a front end like the Python module (no experiments/cli/ header and no CLI:: outside it); and the
# checker itself refusing a fixture that breaks each rule.
set(architecture_check /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_architecture.py)
add_test(NAME architecture:function_length COMMAND ${architecture_check} ${PROJECT_SOURCE_DIR} function-length)
add_test(NAME architecture:front_ends_independent COMMAND ${architecture_check} ${PROJECT_SOURCE_DIR} front-ends)
add_test(NAME architecture:checker_refuses_long_function
  COMMAND ${architecture_check} ${CMAKE_CURRENT_SOURCE_DIR}/architecture/fixtures function-length)
add_test(NAME architecture:checker_refuses_cli_include
  COMMAND ${architecture_check} ${CMAKE_CURRENT_SOURCE_DIR}/architecture/fixtures front-ends)
set_tests_properties(architecture:checker_refuses_long_function PROPERTIES
  PASS_REGULAR_EXPRESSION "long_function.cpp:2: longFunction is 133 lines, more than 120")
set_tests_properties(architecture:checker_refuses_cli_include PROPERTIES
  PASS_REGULAR_EXPRESSION "uses_cli.cpp:2: includes a command-line header")
set_tests_properties(architecture:function_length architecture:front_ends_independent
  architecture:checker_refuses_long_function architecture:checker_refuses_cli_include PROPERTIES LABELS "architecture")

# Every shell command of README.md and docs/*.md, run in a scratch copy of the tree's layout
# (tests/docs/run_doc_commands.py: a few skipped or shortened, each rule with its reason), so that
# the manual cannot drift from the program. Needs the Python module (docs/python.md's commands).
if(TARGET biped_python)
  add_test(NAME docs:commands
    COMMAND ${BIPED_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_doc_commands.py
            --source-dir ${PROJECT_SOURCE_DIR} --build-dir ${CMAKE_BINARY_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/doc_commands)
  set_tests_properties(docs:commands PROPERTIES LABELS "docs" TIMEOUT 1200)
endif()
