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

# Sanitizer build (scripts/sanitize.sh builds build-asan with -DBIPED_SANITIZE=address,undefined):
# every target, plugins included, compiled and linked with the sanitizers; -O1 -g and no NDEBUG
# (Simbody 3.7, above). UBSan findings are errors (-fno-sanitize-recover), so a test fails on one.
set(BIPED_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined (empty: none)")
# Fuzz build (scripts/fuzz.sh's build-fuzz, tests/fuzz/): clang's libFuzzer targets of the parsers,
# everything instrumented for coverage (fuzzer-no-link) and under ASan + UBSan.
option(BIPED_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang)" OFF)
if(BIPED_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BIPED_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(NOT BIPED_SANITIZE)
    set(BIPED_SANITIZE address,undefined)
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(BIPED_SANITIZE)
  add_compile_options(-fsanitize=${BIPED_SANITIZE} -fno-omit-frame-pointer -O1 -g)
  add_link_options(-fsanitize=${BIPED_SANITIZE})
  if(BIPED_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()
# Benchmarks are built with the tests unless turned off (the sanitizer build does not need them).
option(BIPED_BENCHMARKS "Build the benchmarks (tests/benchmarks, run by scripts/bench.sh)" ON)

add_subdirectory(biped)
add_subdirectory(gaits)
add_subdirectory(controllers)
add_subdirectory(experiments)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
