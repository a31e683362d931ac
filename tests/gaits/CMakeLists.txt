# Tests of the gait library (issue 3).
biped_test(test_gaits
  test_gait_reference.cpp
  test_gait_kinematics.cpp
  test_gait_parameters.cpp
  test_gait_hold.cpp
  test_bezier.cpp
  test_virtual_constraints.cpp
  test_hybrid_zero_dynamics.cpp
  test_zero_dynamics_gait.cpp
  test_frozen_mass_orbits.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
)
target_link_libraries(test_gaits PRIVATE biped_gaits)

# The direct collocation designer (issue 21): its Jacobian and a RABBIT design warm-started from
# the shipped gait.
biped_test(test_gait_collocation test_gait_collocation.cpp)
target_link_libraries(test_gait_collocation PRIVATE biped_gaits)
