# The example controller plugin (PD + gravity compensation) as a loadable module, example_pd.so.
# Two ways to build it:
#  - by the project's build (controllers/CMakeLists.txt adds this directory), so tests load it;
#  - standalone, against the project's headers only (a plugin links no project library):
#      cmake -S controllers/plugins/example_pd -B build-plugin [-DBIPED_SOURCE_DIR=/path/to/biped]
#      cmake --build build-plugin        # -> build-plugin/example_pd.so
cmake_minimum_required(VERSION 3.20)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(biped_example_pd LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release)
  endif()
  set(BIPED_SOURCE_DIR "${CMAKE_CURRENT_LIST_DIR}/../../.." CACHE PATH "biped source tree (for its headers)")
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
else()
  set(BIPED_SOURCE_DIR "${PROJECT_SOURCE_DIR}")
endif()

add_library(example_pd MODULE example_pd.cpp)
# example_pd.so, not libexample_pd.so: it is loaded by path, never linked.
set_target_properties(example_pd PROPERTIES PREFIX "")
target_include_directories(example_pd PRIVATE "${BIPED_SOURCE_DIR}")
target_link_libraries(example_pd PRIVATE Eigen3::Eigen)
