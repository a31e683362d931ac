# The robot, one room per sub-folder: support/ (parameters, the TOML reading layer, time expressions, files),
# model/ (the robot description and its chain geometry), dynamics/ (closed-form dynamics, the
# nominal and actual terms, the impact map), plants/ (the Simbody tree with the actual plant as a
# custom force, and the closed-form RK4 plant).
add_library(biped_model
  support/data_directory.cpp
  support/elf_check.cpp
  support/child_process.cpp
  support/text_file.cpp
  support/writable_path.cpp
  support/atomic_file.cpp
  support/directory_lock.cpp
  support/toml_reader.cpp
  support/name_suggestion.cpp
  support/parameters.cpp
  support/time_expression.cpp
  model/types.cpp
  model/robot_description.cpp
  model/chain_geometry.cpp
  model/robot_export.cpp
  model/robot_import.cpp
  dynamics/planar_dynamics.cpp
  dynamics/robot_model.cpp
  dynamics/biped_dynamics.cpp
  dynamics/impact_map.cpp
  plants/simbody_biped.cpp
  plants/actual_plant_force.cpp
  plants/plant_backend.cpp
  plants/simbody_plant.cpp
  plants/closed_form_plant.cpp
)
target_include_directories(biped_model PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/biped>)
# The data folder is found relative to the binary, through the install layout (support/data_directory.hpp).
target_compile_definitions(biped_model PRIVATE BIPED_DATA_SUBDIR="${BIPED_DATA_SUBDIR}")
target_link_libraries(biped_model
  PUBLIC Eigen3::Eigen ${Simbody_LIBRARIES} ${CMAKE_DL_LIBS}
  PRIVATE tomlplusplus::tomlplusplus muparser::muparser)
target_include_directories(biped_model SYSTEM PUBLIC ${Simbody_INCLUDE_DIR})
# Simbody's headers use std::iterator (deprecated in C++17) and trip a GCC 12 -Warray-bounds
# false positive in Rotation; silence those two.
target_compile_options(biped_model PUBLIC -Wno-deprecated-declarations -Wno-array-bounds)

# Robots from URDF (urdfdom) and MJCF (MuJoCo's compiler): biped_import, linked by the biped program
# and the Python module only (robot_import.hpp's registered readers), so the libraries of the CMake
# package need neither. find_library rather than Debian's mujocoConfig.cmake, whose target names an
# include directory that does not exist.
find_path(BIPED_MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(BIPED_MUJOCO_LIBRARY mujoco REQUIRED)
find_path(BIPED_URDFDOM_INCLUDE_DIR urdf_parser/urdf_parser.h REQUIRED)
find_library(BIPED_URDFDOM_MODEL_LIBRARY urdfdom_model REQUIRED)
add_library(biped_import import/foreign_readers.cpp import/urdf_reader.cpp import/mjcf_reader.cpp)
target_include_directories(biped_import SYSTEM PRIVATE ${BIPED_MUJOCO_INCLUDE_DIR} ${BIPED_URDFDOM_INCLUDE_DIR})
target_link_libraries(biped_import PUBLIC biped_model PRIVATE ${BIPED_MUJOCO_LIBRARY} ${BIPED_URDFDOM_MODEL_LIBRARY})
