# Gait library: walking patterns as joint references (Cartesian plan + closed-form IK).
add_library(biped_gaits
  gait.cpp
  gait_table.cpp
  polynomial_segment.cpp
  planned_gait.cpp
  builtin_gaits.cpp
  posture_hold.cpp
  bezier.cpp
  virtual_constraints.cpp
  hybrid_zero_dynamics.cpp
  gait_optimizer.cpp
  frozen_mass_orbits.cpp
  periodic_gait_file.cpp
  zero_dynamics_gait.cpp
  gait_design_limits.cpp
  collocation_transcription.cpp
  collocation_optimizer.cpp
)
target_include_directories(biped_gaits PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/biped>)
find_package(NLopt REQUIRED)
# IPOPT (Debian's coinor-libipopt-dev, with MUMPS) for the collocation designer.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
target_link_libraries(biped_gaits PUBLIC biped_model PRIVATE NLopt::nlopt PkgConfig::IPOPT)
