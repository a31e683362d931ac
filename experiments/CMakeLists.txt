# Scenarios, simulation, reports and the `biped` command line.
add_library(biped_experiments
  cli_common.cpp
  cli_model.cpp
  svg_canvas.cpp
)
target_include_directories(biped_experiments PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(biped_experiments PUBLIC biped_model CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(biped main.cpp)
target_link_libraries(biped PRIVATE biped_experiments)
set_target_properties(biped PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
