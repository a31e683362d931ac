# The example controller plugin (pd_limited) as a loadable module, example_pd.so.
# Two ways to build it:
#  - by the project's build (controllers/CMakeLists.txt adds this directory), so tests load it;
#  - standalone, against the installed package (docs/installing.md; the package installs a copy of
#    this folder in <prefix>/share/doc/biped/examples/example_pd):
#      cmake -S example_pd -B build-plugin [-DCMAKE_PREFIX_PATH=<prefix>]
#      cmake --build build-plugin        # -> build-plugin/example_pd.so
# Either way it builds against biped::plugin: the headers and Eigen, no library (a plugin resolves
# the project's symbols against the program that loads it).
cmake_minimum_required(VERSION 3.20)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(biped_example_pd LANGUAGES CXX)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release)
  endif()
  find_package(biped 0.1 REQUIRED COMPONENTS plugin)
endif()

add_library(example_pd MODULE example_pd.cpp)
# example_pd.so, not libexample_pd.so: it is loaded by path, never linked.
set_target_properties(example_pd PROPERTIES PREFIX "")
target_link_libraries(example_pd PRIVATE biped::plugin)
