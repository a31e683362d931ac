# biped: simulation and control workbench for planar biped robots.
cmake_minimum_required(VERSION 3.20)
project(biped VERSION 0.1.0 LANGUAGES CXX)
# SPDX identifier of the licence, Apache-2.0 as Simbody's and MuJoCo's: in `biped --version`, the
# Python module's __license__, the CMake package and the .deb's copyright (below).
set(BIPED_LICENSE "Apache-2.0")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Debian's Simbody 3.7 has State members that exist only without NDEBUG: any file including
# Simbody compiled with -DNDEBUG corrupts memory (docs/installing.md, "A C++ program against the
# libraries"). CMake's optimized build types add -DNDEBUG, so set their flags ourselves. Without
# NDEBUG Eigen would check every coefficient access and size at run time (7 % of the closed loop's
# instructions, docs/performance.md): EIGEN_NO_DEBUG turns off Eigen's checks alone, which the
# Debug and sanitizer builds keep. It changes no layout, so plugins built without it match.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DEIGEN_NO_DEBUG" CACHE STRING "Release flags (no -DNDEBUG: Simbody 3.7)" FORCE)
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g -DEIGEN_NO_DEBUG" CACHE STRING "RelWithDebInfo flags (no -DNDEBUG: Simbody 3.7)" FORCE)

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
# Fuzz build (build-asan of scripts/sanitize.sh and scripts/fuzz.sh, tests/fuzz/): clang's libFuzzer targets of the parsers,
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
  # Reports need file:line only: clang's line tables build the sanitizer tree faster than full -g.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    set(sanitize_debug -gline-tables-only)
  else()
    set(sanitize_debug -g)
  endif()
  add_compile_options(-fsanitize=${BIPED_SANITIZE} -fno-omit-frame-pointer -O1 ${sanitize_debug})
  add_link_options(-fsanitize=${BIPED_SANITIZE})
  if(BIPED_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()
# Benchmarks are built with the tests unless turned off (the sanitizer build does not need them).
option(BIPED_BENCHMARKS "Build the benchmarks (tests/benchmarks, run by scripts/bench.sh)" ON)

# The shipped data (robots, gains, scenarios, sweeps, gait files, report scripts) is one folder laid
# out like the source tree, installed as <prefix>/${BIPED_DATA_SUBDIR}; programs find it relative to
# their own location (biped/support/data_directory.hpp). The build tree gets the same layout: a link
# <build>/share/biped -> the source tree, so build/bin/biped and the tests need no compiled-in path.
include(GNUInstallDirs)
set(BIPED_DATA_SUBDIR "${CMAKE_INSTALL_DATADIR}/biped")
if(NOT IS_ABSOLUTE "${BIPED_DATA_SUBDIR}")
  get_filename_component(data_parent "${CMAKE_BINARY_DIR}/${BIPED_DATA_SUBDIR}" DIRECTORY)
  file(MAKE_DIRECTORY "${data_parent}")
  file(CREATE_LINK "${PROJECT_SOURCE_DIR}" "${CMAKE_BINARY_DIR}/${BIPED_DATA_SUBDIR}" SYMBOLIC)
endif()

add_subdirectory(biped)
add_subdirectory(gaits)
add_subdirectory(controllers)
add_subdirectory(experiments)

# Install (docs/installing.md): the program, the data, the docs, the headers, the static libraries
# and the CMake package biped (targets biped::model, ::gaits, ::controllers, ::engine, ::experiments,
# ::plugin, ::biped). Two export sets: a plugin needs only Eigen (find_package(biped COMPONENTS
# plugin)); the libraries need everything the project links.
set(biped_libraries biped_model biped_gaits biped_controllers biped_engine biped_experiments)
foreach(target ${biped_libraries} biped_plugin)
  string(REPLACE "biped_" "" export_name ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
endforeach()
set_target_properties(biped PROPERTIES EXPORT_NAME biped)
install(TARGETS biped biped_plugin EXPORT bipedPluginTargets
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${biped_libraries} EXPORT bipedTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
set(biped_package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/biped)
install(EXPORT bipedPluginTargets NAMESPACE biped:: DESTINATION ${biped_package_dir})
install(EXPORT bipedTargets NAMESPACE biped:: DESTINATION ${biped_package_dir})
# Headers keep the source tree's include paths ("controllers/plugin_api.hpp") under include/biped/.
foreach(room biped gaits controllers experiments)
  file(GLOB_RECURSE room_headers RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS ${room}/*.hpp)
  foreach(header ${room_headers})
    if(NOT header MATCHES "^controllers/plugins/")
      get_filename_component(header_dir ${header} DIRECTORY)
      install(FILES ${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/biped/${header_dir})
    endif()
  endforeach()
endforeach()
# The data (component data: also what `pip install .` ships beside the module, setup.py).
install(DIRECTORY biped/robots DESTINATION ${BIPED_DATA_SUBDIR}/biped COMPONENT data)
install(DIRECTORY controllers/gains DESTINATION ${BIPED_DATA_SUBDIR}/controllers COMPONENT data)
install(DIRECTORY gaits/periodic DESTINATION ${BIPED_DATA_SUBDIR}/gaits COMPONENT data)
install(DIRECTORY experiments/scenarios experiments/sweeps DESTINATION ${BIPED_DATA_SUBDIR}/experiments COMPONENT data)
install(DIRECTORY experiments/report DESTINATION ${BIPED_DATA_SUBDIR}/experiments COMPONENT data FILES_MATCHING PATTERN "*.py")
install(PROGRAMS experiments/slurm/submit.sh experiments/slurm/parallel.sh
  DESTINATION ${BIPED_DATA_SUBDIR}/experiments/slurm COMPONENT data)
install(FILES experiments/slurm/sweep_array.sbatch experiments/slurm/merge.sbatch
  DESTINATION ${BIPED_DATA_SUBDIR}/experiments/slurm COMPONENT data)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The licence (BIPED_LICENSE, at the top): LICENSE is its text; `copyright` is the machine-readable
# form Debian packages carry in their doc folder (the .deb's, docs/installing.md).
file(WRITE ${CMAKE_BINARY_DIR}/copyright
"Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/
Upstream-Name: biped
Source: the biped source tree (README.md)

Files: *
Copyright: 2026 the biped authors
License: ${BIPED_LICENSE}
 Licensed under the Apache License, Version 2.0 (the \"License\"); you may not use this
 software except in compliance with the License. Unless required by applicable law or agreed to
 in writing, software distributed under the License is distributed on an \"AS IS\" BASIS,
 WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
 .
 The full text is LICENSE in this folder; on Debian systems also
 /usr/share/common-licenses/Apache-2.0.
")
install(FILES LICENSE ${CMAKE_BINARY_DIR}/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY controllers/plugins/example_pd DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)

include(CMakePackageConfigHelpers)
file(WRITE ${CMAKE_BINARY_DIR}/bipedConfig.cmake.in [=[
# biped's CMake package: find_package(biped [COMPONENTS plugin])
#   biped::plugin       headers + Eigen, for a controller plugin (a MODULE library)
#   biped::biped        the installed program
#   biped::model, biped::gaits, biped::controllers, biped::engine, biped::experiments
#                       the static libraries (not with COMPONENTS plugin alone; they need Simbody,
#                       NLopt, IPOPT, toml++, muParser, CLI11, nlohmann_json, HDF5)
#   biped_DATA_DIR      the installed data folder (robots, gains, scenarios, sweeps)
#   biped_LICENSE       the licence's SPDX identifier (Apache-2.0; the text: the doc folder's LICENSE)
@PACKAGE_INIT@
# Before any find_dependency: a dependency's own config may redefine PACKAGE_PREFIX_DIR.
set_and_check(biped_DATA_DIR "@PACKAGE_BIPED_DATA_SUBDIR@")
set(biped_LICENSE "@BIPED_LICENSE@")
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.3 NO_MODULE)
include("${CMAKE_CURRENT_LIST_DIR}/bipedPluginTargets.cmake")
set(biped_libraries_wanted TRUE)
if(biped_FIND_COMPONENTS)
  set(biped_libraries_wanted FALSE)
  foreach(component ${biped_FIND_COMPONENTS})
    if(component STREQUAL "libraries")
      set(biped_libraries_wanted TRUE)
    elseif(NOT component STREQUAL "plugin")
      set(biped_FOUND FALSE)
      set(biped_NOT_FOUND_MESSAGE "unknown component '${component}'; valid: plugin, libraries")
      return()
    endif()
  endforeach()
endif()
if(biped_libraries_wanted)
  find_dependency(Simbody)
  find_dependency(tomlplusplus)
  find_dependency(muparser)
  find_dependency(NLopt)
  find_dependency(PkgConfig)
  pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
  find_dependency(CLI11)
  find_dependency(nlohmann_json)
  pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
  find_dependency(Threads)
  include("${CMAKE_CURRENT_LIST_DIR}/bipedTargets.cmake")
endif()
]=])
configure_package_config_file(${CMAKE_BINARY_DIR}/bipedConfig.cmake.in ${CMAKE_BINARY_DIR}/bipedConfig.cmake
  INSTALL_DESTINATION ${biped_package_dir} PATH_VARS BIPED_DATA_SUBDIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/bipedConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/bipedConfig.cmake ${CMAKE_BINARY_DIR}/bipedConfigVersion.cmake
  DESTINATION ${biped_package_dir})

# Installing (and cpack) takes the build as it is, without building `all` first, so the install
# tests never rebuild the tree they test.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
# `cpack -G DEB` in the build folder makes biped_<version>_<arch>.deb (prefix /usr); its runtime
# dependencies come from dpkg-shlibdeps, plus the Python packages the figures need.
set(CPACK_PACKAGE_NAME biped)
set(CPACK_PACKAGE_VENDOR "biped")
set(CPACK_PACKAGE_CONTACT "biped maintainers <biped@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Simulation and control workbench for planar biped robots")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# python3-pil: `biped animate` writes .gif through Pillow; python3-h5py: the figures of a run recorded as HDF5.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-numpy, python3-matplotlib, python3-pil, python3-h5py")
set(CPACK_RESOURCE_FILE_LICENSE ${CMAKE_SOURCE_DIR}/LICENSE)
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libeigen3-dev, libsimbody-dev, libnlopt-cxx-dev, coinor-libipopt-dev, libtomlplusplus-dev, libmuparser-dev, libcli11-dev, nlohmann-json3-dev")
include(CPack)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
