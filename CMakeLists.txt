cmake_minimum_required(VERSION 3.25)
# C too: PCL's VTK dependency looks for MPI::MPI_C.
project(cleanmap VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(CLEANMAP_BUILD_TESTS "Build unit and integration tests" ON)
option(CLEANMAP_BUILD_BENCH "Build benchmarks" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CleanmapDependencies)

# Warnings on for our own code only (set per target so third-party headers stay quiet).
add_library(cleanmap_warnings INTERFACE)
target_compile_options(cleanmap_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                   -Wnon-virtual-dtor -Wconversion -Wno-sign-conversion)

if(CLEANMAP_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()
include(CleanmapHelpers)

add_subdirectory(perception)
add_subdirectory(mapstore)
add_subdirectory(pipeline)
add_subdirectory(sim)
add_subdirectory(api)
add_subdirectory(server)
if(CLEANMAP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(CLEANMAP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
