# A program outside the repository that runs crossings through the engine's installed package:
# find_package(bridgemc) and bridgemc::engine, nothing of the source tree. Built and run by the
# test "engine package" (check.cmake) against a copy installed with `cmake --install`.
cmake_minimum_required(VERSION 3.25)
project(bridgemc_engine_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(bridgemc REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE bridgemc::engine)

# The package is the public face only: an engine internal must not be found.
get_target_property(dirs bridgemc::engine_api INTERFACE_INCLUDE_DIRECTORIES)
foreach(dir ${dirs})
  if(EXISTS "${dir}/deck/static_basis.hpp" OR EXISTS "${dir}/coupling/crossing_tables.hpp")
    message(FATAL_ERROR "the installed package exposes the engine's internals in ${dir}")
  endif()
endforeach()
