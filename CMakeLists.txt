# biped: simulation and control workbench for planar biped robots.
cmake_minimum_required(VERSION 3.20)
project(biped VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Debian's Simbody 3.7 has State members that exist only without NDEBUG: any file including
# Simbody compiled with -DNDEBUG corrupts memory (shared/reference/toolchain-notes.md). CMake's
# optimized build types add -DNDEBUG, so set their flags ourselves.
set(CMAKE_CXX_FLAGS_RELEASE "-O2" CACHE STRING "Release flags (no -DNDEBUG: Simbody 3.7)" FORCE)
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g" CACHE STRING "RelWithDebInfo flags (no -DNDEBUG: Simbody 3.7)" FORCE)

find_package(Simbody REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(muparser REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

add_compile_options(-Wall -Wextra)

add_subdirectory(biped)
add_subdirectory(gaits)
add_subdirectory(controllers)
add_subdirectory(experiments)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
