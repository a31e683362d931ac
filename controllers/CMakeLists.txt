# Control laws (CTC, IABC with its SRWNN observers, the backstepping ablation), their registry
# with defaults from gains/paper.toml, and the plugin loader; plus the example plugin.
add_library(biped_controllers
  underactuation.cpp
  srwnn.cpp
  srwnn_adaptation.cpp
  computed_torque.cpp
  adaptive_backstepping.cpp
  dense_qp.cpp
  contact_torque_filter.cpp
  controller_gains.cpp
  controller_registry.cpp
  plugin_loader.cpp
)
target_include_directories(biped_controllers PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/biped>)
target_link_libraries(biped_controllers PUBLIC biped_model ${CMAKE_DL_LIBS})
# Plugins are not linked against the project's libraries; they resolve those symbols against the
# program that loads them, so every executable linking this library exports its symbols.
target_link_options(biped_controllers INTERFACE -rdynamic)

# What a plugin builds against (biped::plugin, also in the installed package): the headers and
# Eigen, no library, for the reason above.
add_library(biped_plugin INTERFACE)
target_include_directories(biped_plugin INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/biped>)
target_link_libraries(biped_plugin INTERFACE Eigen3::Eigen)
target_compile_features(biped_plugin INTERFACE cxx_std_17)
add_library(biped::plugin ALIAS biped_plugin)

add_subdirectory(plugins/example_pd)
