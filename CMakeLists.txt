# pavetwin: a digital twin of asphalt compaction (CT imaging, sphere-cluster reconstruction,
# DEM compaction with the EVCM contact model, lab-versus-simulation comparison).
cmake_minimum_required(VERSION 3.25)
# C is enabled because Debian's VTK config needs it.
project(pavetwin VERSION 0.1.0 DESCRIPTION "Digital twin of asphalt compaction" LANGUAGES C CXX)

option(PAVETWIN_BUILD_TESTS "Build the Catch2 test suite" ON)
# -march=native for the project's own code: 10-15 % faster DEM on the bench host (bench/README.md),
# but the binaries then run only on CPUs like the build machine's, and results differ from a generic
# build in the last bits (fused multiply-adds); they stay independent of the thread count (tests/test_dem_threads.cpp).
option(PAVETWIN_NATIVE "Compile for this machine's CPU (-march=native)" OFF)
# Domain decomposition over Open MPI (dem/domain.h): the library twin_dem_mpi and its tests, run under
# mpirun. The default build stays MPI-free.
option(PAVETWIN_MPI "Build the MPI domain decomposition (Open MPI) and its tests" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(cmake/pavetwin_target.cmake)

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

# Where the paper's tables, scenes and the sample stack live when running from the build tree.
set(PAVETWIN_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data" CACHE PATH "pavetwin data directory")

add_subdirectory(common)
add_subdirectory(dem)
add_subdirectory(imaging)
add_subdirectory(reconstruct)
add_subdirectory(compare)
add_subdirectory(apps)

if(PAVETWIN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PAVETWIN_MPI)
  add_subdirectory(bench)
endif()
