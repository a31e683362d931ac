# Control laws (CTC, IABC with its SRWNN observers, the backstepping ablation), their registry
# with defaults from gains/paper.toml, and the plugin loader; plus the example plugin.
add_library(biped_controllers
  underactuation.cpp
  srwnn.cpp
  srwnn_adaptation.cpp
  computed_torque.cpp
  adaptive_backstepping.cpp
  controller_gains.cpp
  controller_registry.cpp
  plugin_loader.cpp
)
target_include_directories(biped_controllers PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(biped_controllers
  PRIVATE BIPED_CONTROLLER_GAINS_DIR="${PROJECT_SOURCE_DIR}/controllers/gains")
target_link_libraries(biped_controllers
  PUBLIC biped_model ${CMAKE_DL_LIBS}
  PRIVATE tomlplusplus::tomlplusplus)
# Plugins are not linked against the project's libraries; they resolve those symbols against the
# program that loads them, so every executable linking this library exports its symbols.
target_link_options(biped_controllers INTERFACE -rdynamic)

add_subdirectory(plugins/example_pd)
