# The simulation engine (engine/: scenario, closed loop, runner) is a library of its own that
# knows nothing of sweeps, reports or the command line; batch/ (sweeps), report/ (reports,
# figures) and cli/ (the `biped` command line) build on it.
find_package(Threads REQUIRED)
add_library(biped_engine
  engine/closed_loop.cpp
  engine/event_location.cpp
  engine/monitors.cpp
  engine/stop_request.cpp
  engine/json_values.cpp
  engine/scenario.cpp
  engine/session.cpp
  engine/run_outputs.cpp
  engine/timeseries.cpp
  engine/timeseries_hdf5.cpp
)
target_include_directories(biped_engine PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/biped>)
# HDF5's C library (libhdf5-dev, through pkg-config: CMake's FindHDF5 needs the C language
# enabled, here and in every project that uses the package): record_format = "hdf5".
find_package(PkgConfig REQUIRED)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
target_link_libraries(biped_engine
  PUBLIC biped_model biped_gaits biped_controllers nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::HDF5)

# batch/ (sweeps) and report/ (the reproduction, reports, figures, animations) over the engine:
# what every front end shares. No command-line parsing: the Python module links this.
add_library(biped_experiments
  batch/sweep_common.cpp
  batch/sweep_file.cpp
  batch/sweep_results.cpp
  batch/sweep_workers.cpp
  report/animation_output.cpp
  report/reproduction.cpp
  report/reproduction_report.cpp
  report/shell_command.cpp
  report/svg_canvas.cpp
  report/walk_animation.cpp
)
target_include_directories(biped_experiments PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/biped>)
target_compile_definitions(biped_experiments PRIVATE BIPED_VERSION="${PROJECT_VERSION}")
target_link_libraries(biped_experiments
  PUBLIC biped_engine nlohmann_json::nlohmann_json
  PRIVATE Threads::Threads)

# The `biped` command line (cli/): one subcommand per file, each a thin face over the session,
# the sweeps and the reports; the only code that knows CLI11. A library for the program and for
# the tests that run commands in process.
add_library(biped_cli STATIC
  cli/cli_common.cpp
  cli/cli_model.cpp
  cli/cli_gait.cpp
  cli/cli_gait_optimize.cpp
  cli/cli_gait_check.cpp
  cli/cli_simulate.cpp
  cli/cli_reproduce.cpp
  cli/cli_sweep.cpp
  cli/cli_animate.cpp
  cli/cli_export.cpp
  cli/cli_import.cpp
  cli/cli_errors.cpp
)
target_link_libraries(biped_cli PUBLIC biped_experiments biped_import CLI11::CLI11)

add_executable(biped cli/main.cpp)
target_link_libraries(biped PRIVATE biped_cli)
target_compile_definitions(biped PRIVATE BIPED_VERSION="${PROJECT_VERSION}" BIPED_LICENSE="${BIPED_LICENSE}")
set_target_properties(biped PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The Python module `biped` (option BIPED_PYTHON, on when pybind11 is found; docs/python.md).
add_subdirectory(python)
