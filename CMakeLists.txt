# C++ parts built with CMake: the LIGGGHTS plugin library, the DEM-only
# driver and the GoogleTest/ctest suite. OpenFOAM parts are built by wmake
# (see Allwmake); ctest drives them through scripts.
cmake_minimum_required(VERSION 3.18)
project(granularSuite LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 14)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(MPI REQUIRED COMPONENTS CXX)
find_package(GTest REQUIRED)

set(GF_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
set(GF_PLATFORM ${GF_ROOT}/platforms)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${GF_PLATFORM}/lib)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${GF_PLATFORM}/bin)

find_path(LIGGGHTS_INCLUDE_DIR lammps.h PATHS /usr/include/liggghts REQUIRED)
find_library(LIGGGHTS_LIBRARY liggghts REQUIRED)

enable_testing()
add_subdirectory(liggghts-plugins)
add_subdirectory(tests)
