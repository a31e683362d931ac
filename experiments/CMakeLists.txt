# Scenarios, simulation, reports and the `biped` command line.
find_package(Threads REQUIRED)
add_library(biped_experiments
  cli_common.cpp
  cli_model.cpp
  cli_gait.cpp
  cli_simulate.cpp
  cli_reproduce.cpp
  reproduction_report.cpp
  cli_sweep.cpp
  svg_canvas.cpp
  closed_loop.cpp
  scenario.cpp
  scenario_runner.cpp
  sweep.cpp
)
target_include_directories(biped_experiments PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(biped_experiments PRIVATE BIPED_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BIPED_VERSION="${PROJECT_VERSION}")
target_link_libraries(biped_experiments
  PUBLIC biped_model biped_gaits biped_controllers CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus Threads::Threads)

add_executable(biped main.cpp)
target_link_libraries(biped PRIVATE biped_experiments)
set_target_properties(biped PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
