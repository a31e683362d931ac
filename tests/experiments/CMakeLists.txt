biped_test(test_experiments test_closed_loop.cpp test_reproduce.cpp test_contact.cpp test_zero_dynamics_walk.cpp
  test_event_location.cpp test_robot_limits.cpp
  test_run_outputs.cpp test_schema_tables.cpp test_timeseries.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp)
target_link_libraries(test_experiments PRIVATE biped_cli)

# Sweeps (issue 5): the engine as a library, and the `biped sweep` executable as a child process.
biped_test(test_sweep test_sweep.cpp test_sweep_cli.cpp test_simulate_cli.cpp test_gait_optimize_cli.cpp)
target_link_libraries(test_sweep PRIVATE biped_cli)
target_compile_definitions(test_sweep PRIVATE BIPED_EXECUTABLE="$<TARGET_FILE:biped>")
add_dependencies(test_sweep biped)

# The cluster scripts of experiments/slurm/: a real single-node Slurm cluster started and stopped
# by the script (needs root; exit 77 = skipped otherwise), and the GNU parallel equivalent.
add_test(NAME slurm:local_cluster
  COMMAND ${PROJECT_SOURCE_DIR}/experiments/slurm/local_cluster_test.sh $<TARGET_FILE:biped>
          ${PROJECT_SOURCE_DIR}/experiments/slurm/test_sweep.toml 3)
set_tests_properties(slurm:local_cluster PROPERTIES LABELS "slurm;cluster" SKIP_RETURN_CODE 77 TIMEOUT 600)
# A fresh output directory each time: a stale one from an edited test_sweep.toml would be refused.
add_test(NAME slurm:gnu_parallel
  COMMAND /bin/sh -c "rm -rf \"$1\" && BIPED=\"$2\" \"$3\" \"$4\" \"$1\" 3 2" gnu_parallel
          ${CMAKE_CURRENT_BINARY_DIR}/gnu_parallel_sweep $<TARGET_FILE:biped>
          ${PROJECT_SOURCE_DIR}/experiments/slurm/parallel.sh ${PROJECT_SOURCE_DIR}/experiments/slurm/test_sweep.toml)
set_tests_properties(slurm:gnu_parallel PROPERTIES LABELS "slurm;cluster" TIMEOUT 300)

# The animated walk (issue 11): frames against the kinematics, `biped animate` and
# `biped simulate --animate` as a child process (pages, GIFs, errors); and the page in a real
# headless browser (chromium from scripts/install-deps.sh; skipped, exit 77, only without it).
biped_test(test_animate test_animate.cpp)
target_link_libraries(test_animate PRIVATE biped_cli)
target_compile_definitions(test_animate PRIVATE BIPED_EXECUTABLE="$<TARGET_FILE:biped>")
add_dependencies(test_animate biped)
add_test(NAME browser:animated_walk
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/browser_animation_test.sh $<TARGET_FILE:biped> ${CMAKE_CURRENT_BINARY_DIR}/browser_animation)
set_tests_properties(browser:animated_walk PROPERTIES LABELS "browser;animation" SKIP_RETURN_CODE 77 TIMEOUT 120)

# Figures fit for a paper (issue 11): the style table, the plot scripts' PNG/PDF/SVG output,
# `biped sweep plot` as a child process (default series, one-line errors), the walk picture.
biped_test(test_figures test_figures.cpp)
target_link_libraries(test_figures PRIVATE biped_cli)
target_compile_definitions(test_figures PRIVATE BIPED_EXECUTABLE="$<TARGET_FILE:biped>")
add_dependencies(test_figures biped)

# The command line where a new user trips (issue 11, item 7), and the example plugin walking.
biped_test(test_cli test_cli_friction.cpp)
target_link_libraries(test_cli PRIVATE biped_cli)
target_compile_definitions(test_cli PRIVATE BIPED_EXECUTABLE="$<TARGET_FILE:biped>" BIPED_VERSION="${PROJECT_VERSION}"
  BIPED_LICENSE="${BIPED_LICENSE}" EXAMPLE_PD_PLUGIN_PATH="$<TARGET_FILE:example_pd>")
add_dependencies(test_cli biped example_pd)

# Export to MJCF and URDF (issue 12, item 3): MuJoCo (libmujoco-dev) as a second engine, its M and
# bias forces against the closed form at random states; the URDF through urdfdom (liburdfdom-dev);
# `biped export` as a child process. Both packages come from scripts/install-deps.sh (so CI runs
# the test); without them the test is not built, and configuring says so. (find_library rather
# than Debian's mujocoConfig.cmake, whose target names an include directory that does not exist.)
find_path(BIPED_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(BIPED_MUJOCO_LIBRARY mujoco)
find_path(BIPED_URDFDOM_INCLUDE_DIR urdf_parser/urdf_parser.h)
find_library(BIPED_URDFDOM_MODEL_LIBRARY urdfdom_model)
if(BIPED_MUJOCO_INCLUDE_DIR AND BIPED_MUJOCO_LIBRARY AND BIPED_URDFDOM_INCLUDE_DIR AND BIPED_URDFDOM_MODEL_LIBRARY)
  biped_test(test_export test_export.cpp)
  target_include_directories(test_export SYSTEM PRIVATE ${BIPED_MUJOCO_INCLUDE_DIR} ${BIPED_URDFDOM_INCLUDE_DIR})
  target_link_libraries(test_export PRIVATE biped_cli ${BIPED_MUJOCO_LIBRARY} ${BIPED_URDFDOM_MODEL_LIBRARY})
  target_compile_definitions(test_export PRIVATE BIPED_EXECUTABLE="$<TARGET_FILE:biped>")
  add_dependencies(test_export biped)
  # Import from URDF and MJCF (biped import, --robot FILE.urdf|.xml): round trips and a third-party-style
  # MJCF walker against MuJoCo's own energies.
  biped_test(test_import test_import.cpp)
  target_include_directories(test_import SYSTEM PRIVATE ${BIPED_MUJOCO_INCLUDE_DIR})
  target_link_libraries(test_import PRIVATE biped_cli ${BIPED_MUJOCO_LIBRARY})
  target_compile_definitions(test_import PRIVATE BIPED_EXECUTABLE="$<TARGET_FILE:biped>")
  add_dependencies(test_import biped)
else()
  message(WARNING "test_export not built: MuJoCo (libmujoco-dev) or urdfdom (liburdfdom-dev) not found; "
                  "scripts/install-deps.sh installs both")
endif()

# Bad inputs (issue 13): numbers checked finite and in range with file, key, value and range in the
# message; special and oversized configuration files; --out and the gait CSV size checked before
# writing; integer sweep ranges; the wall-time limit. Loaders as a library and `biped` as a child process.
biped_test(test_bad_inputs test_bad_inputs.cpp)
target_link_libraries(test_bad_inputs PRIVATE biped_cli)
target_compile_definitions(test_bad_inputs PRIVATE BIPED_EXECUTABLE="$<TARGET_FILE:biped>"
  EXAMPLE_PD_PLUGIN_PATH="$<TARGET_FILE:example_pd>"
  PLUGIN_CRASHES_ON_LOAD_PATH="$<TARGET_FILE:plugin_crashes_on_load>"
  PLUGIN_ABORTS_PATH="$<TARGET_FILE:plugin_aborts>"
  PLUGIN_EXITS_ON_LOAD_PATH="$<TARGET_FILE:plugin_exits_on_load>")
add_dependencies(test_bad_inputs biped example_pd plugin_crashes_on_load plugin_aborts plugin_exits_on_load)
