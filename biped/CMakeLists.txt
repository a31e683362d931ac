# The robot: description (data), chain geometry, closed-form and Simbody dynamics, actual plant.
add_library(biped_model
  types.cpp
  text_file.cpp
  parameters.cpp
  time_expression.cpp
  robot_description.cpp
  chain_geometry.cpp
  planar_dynamics.cpp
  biped_dynamics.cpp
  simbody_biped.cpp
  actual_plant_force.cpp
  impact_map.cpp
  plant_backend.cpp
  simbody_plant.cpp
  closed_form_plant.cpp
)
target_include_directories(biped_model PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(biped_model PRIVATE BIPED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(biped_model
  PUBLIC Eigen3::Eigen ${Simbody_LIBRARIES}
  PRIVATE tomlplusplus::tomlplusplus muparser::muparser)
target_include_directories(biped_model SYSTEM PUBLIC ${Simbody_INCLUDE_DIR})
# Simbody's headers use std::iterator (deprecated in C++17) and trip a GCC 12 -Warray-bounds
# false positive in Rotation; silence those two.
target_compile_options(biped_model PUBLIC -Wno-deprecated-declarations -Wno-array-bounds)
