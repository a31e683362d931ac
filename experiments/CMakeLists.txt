# The simulation engine (engine/: scenario, closed loop, runner) is a library of its own that
# knows nothing of sweeps, reports or the command line; batch/ (sweeps), report/ (reports,
# figures) and cli/ (the `biped` command line) build on it.
find_package(Threads REQUIRED)
add_library(biped_engine
  engine/closed_loop.cpp
  engine/json_values.cpp
  engine/scenario.cpp
  engine/scenario_runner.cpp
)
target_include_directories(biped_engine PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/biped>)
target_link_libraries(biped_engine
  PUBLIC biped_model biped_gaits biped_controllers nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus)

add_library(biped_experiments
  batch/sweep_common.cpp
  batch/sweep_file.cpp
  batch/sweep_results.cpp
  batch/sweep_workers.cpp
  report/reproduction_report.cpp
  report/svg_canvas.cpp
  report/walk_animation.cpp
  cli/cli_common.cpp
  cli/cli_model.cpp
  cli/cli_gait.cpp
  cli/cli_gait_optimize.cpp
  cli/cli_simulate.cpp
  cli/cli_reproduce.cpp
  cli/cli_sweep.cpp
  cli/cli_animate.cpp
  cli/shell_command.cpp
  cli/cli_export.cpp
)
target_include_directories(biped_experiments PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/biped>)
target_compile_definitions(biped_experiments PRIVATE BIPED_VERSION="${PROJECT_VERSION}")
target_link_libraries(biped_experiments
  PUBLIC biped_engine CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus Threads::Threads)

add_executable(biped cli/main.cpp)
target_link_libraries(biped PRIVATE biped_experiments)
target_compile_definitions(biped PRIVATE BIPED_VERSION="${PROJECT_VERSION}")
set_target_properties(biped PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The Python module `biped` (option BIPED_PYTHON, on when pybind11 is found; docs/python.md).
add_subdirectory(python)
