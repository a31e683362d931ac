# Fuzz targets of the parsers (tests/fuzz/README.md). Every build has a replay executable per
# target (the target's source with replay_main.cpp) and the ctest fuzz:replay_<target>, which runs
# the regressions (inputs that once crashed or hung) and the seeds. With BIPED_FUZZ=ON (clang,
# build-asan of scripts/sanitize.sh and scripts/fuzz.sh) the libFuzzer executables fuzz_<target> are built as well.
set(fuzz_robot_seeds ${PROJECT_SOURCE_DIR}/biped/robots)
set(fuzz_scenario_seeds ${PROJECT_SOURCE_DIR}/experiments/scenarios)
set(fuzz_sweep_seeds ${PROJECT_SOURCE_DIR}/experiments/sweeps ${PROJECT_SOURCE_DIR}/experiments/slurm/test_sweep.toml)
set(fuzz_gains_seeds ${PROJECT_SOURCE_DIR}/controllers/gains)
set(fuzz_cli_values_seeds ${CMAKE_CURRENT_SOURCE_DIR}/seeds/cli_values)
set(fuzz_targets robot scenario sweep gains cli_values)
set(fuzz_libraries_robot biped_model)
set(fuzz_libraries_scenario biped_engine)
set(fuzz_libraries_sweep biped_experiments)
set(fuzz_libraries_gains biped_controllers)
set(fuzz_libraries_cli_values biped_cli)

foreach(target ${fuzz_targets})
  add_executable(fuzz_${target}_replay fuzz_${target}.cpp replay_main.cpp)
  target_link_libraries(fuzz_${target}_replay PRIVATE ${fuzz_libraries_${target}})
  add_test(NAME fuzz:replay_${target}
    COMMAND fuzz_${target}_replay ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target} ${fuzz_${target}_seeds})
  set_tests_properties(fuzz:replay_${target} PROPERTIES LABELS "fuzz" TIMEOUT 600)
  if(BIPED_FUZZ)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${target} PRIVATE ${fuzz_libraries_${target}})
    # scripts/fuzz.sh reads the seed directories from here.
    string(REPLACE ";" "\n" seeds "${fuzz_${target}_seeds}")
    file(WRITE ${CMAKE_BINARY_DIR}/fuzz/${target}.seeds "${seeds}\n")
  endif()
endforeach()
