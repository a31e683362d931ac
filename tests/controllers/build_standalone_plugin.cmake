# Configures and builds the example plugin as a separate project (ctest script, `cmake -P`),
# and fails unless example_pd.so comes out.
file(REMOVE_RECURSE "${BUILD_DIR}")
execute_process(COMMAND "${CMAKE_COMMAND}" -S "${PLUGIN_SOURCE_DIR}" -B "${BUILD_DIR}" "-DBIPED_SOURCE_DIR=${BIPED_SOURCE_DIR}"
                RESULT_VARIABLE configure_result)
if(NOT configure_result EQUAL 0)
  message(FATAL_ERROR "configuring the standalone example plugin failed (${configure_result})")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" --build "${BUILD_DIR}" RESULT_VARIABLE build_result)
if(NOT build_result EQUAL 0)
  message(FATAL_ERROR "building the standalone example plugin failed (${build_result})")
endif()
if(NOT EXISTS "${BUILD_DIR}/example_pd.so")
  message(FATAL_ERROR "the standalone build did not produce ${BUILD_DIR}/example_pd.so")
endif()
