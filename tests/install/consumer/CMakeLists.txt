# A program outside the project that links the installed static libraries (find_package(biped),
# biped::model); tests/install/install_test.sh builds it against a temporary prefix.
cmake_minimum_required(VERSION 3.20)
project(biped_consumer LANGUAGES CXX)
find_package(biped 0.1 REQUIRED)
add_executable(biped_consumer main.cpp)
target_link_libraries(biped_consumer PRIVATE biped::model)
