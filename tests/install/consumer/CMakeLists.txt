# A program outside the project that links the installed static libraries (find_package(biped),
# biped::model); tests/install/install_test.sh builds it against a temporary prefix.
cmake_minimum_required(VERSION 3.20)
project(biped_consumer LANGUAGES CXX)
find_package(biped 0.1 REQUIRED)
add_executable(biped_consumer main.cpp)
target_link_libraries(biped_consumer PRIVATE biped::model)
# The package names its licence (SPDX), for tools that collect the licences of what a program links.
if(NOT biped_LICENSE STREQUAL "Apache-2.0")
  message(FATAL_ERROR "find_package(biped) gives biped_LICENSE '${biped_LICENSE}', not Apache-2.0")
endif()
