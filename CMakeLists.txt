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
# scripts/test.sh turns this on: a warning in the project's own code fails the build.
option(CLEANMAP_WERROR "Treat warnings in cleanmap's own targets as errors" OFF)
if(CLEANMAP_WERROR)
  target_compile_options(cleanmap_warnings INTERFACE -Werror)
endif()

# scripts/test.sh builds with this on: the whole suite under AddressSanitizer and UBSan.
option(CLEANMAP_SANITIZE "Build everything with ASan and UBSan" OFF)
if(CLEANMAP_SANITIZE)
  # -g1 keeps the line tables the sanitizers' stack traces need and drops the rest of the debug
  # information: the tree is a third of the size, which matters on a machine short of disk.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

if(CLEANMAP_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()
include(CleanmapHelpers)
if(CLEANMAP_BUILD_TESTS)
  cleanmap_postgres_fixture()
endif()

add_subdirectory(common)
add_subdirectory(geometry)
add_subdirectory(perception)
add_subdirectory(maps)
add_subdirectory(mapstore)
add_subdirectory(planning)
add_subdirectory(missionlog)
add_subdirectory(recordings)
add_subdirectory(sim)
add_subdirectory(pipeline)
add_subdirectory(api)
add_subdirectory(server)
if(CLEANMAP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(CLEANMAP_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# libFuzzer targets (fuzz/), built by clang with ASan + UBSan as an external project and run for
# a bounded time by CTest (label fuzz). scripts/install-deps.sh installs clang.
option(CLEANMAP_BUILD_FUZZERS "Build and run the libFuzzer targets (needs clang)" ON)
set(CLEANMAP_FUZZ_SECONDS 15 CACHE STRING "How long CTest runs each fuzzer")
find_program(CLEANMAP_CLANGXX clang++)
find_program(CLEANMAP_CLANG clang)
if(CLEANMAP_BUILD_TESTS AND CLEANMAP_BUILD_FUZZERS AND CLEANMAP_CLANGXX AND CLEANMAP_CLANG)
  include(ExternalProject)
  ExternalProject_Add(fuzzers
    SOURCE_DIR ${PROJECT_SOURCE_DIR}/fuzz
    BINARY_DIR ${PROJECT_BINARY_DIR}/fuzz
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=${CLEANMAP_CLANGXX} -DCMAKE_C_COMPILER=${CLEANMAP_CLANG}
               -DCMAKE_BUILD_TYPE=RelWithDebInfo
    CMAKE_GENERATOR ${CMAKE_GENERATOR}
    BUILD_ALWAYS ON
    INSTALL_COMMAND "")
  foreach(target fuzz_time_strings fuzz_json_bodies fuzz_stored_blobs fuzz_csv_imports
                 fuzz_clouds fuzz_images fuzz_frame_uploads fuzz_mission_logs)
    add_test(NAME ${target}
             COMMAND ${PROJECT_SOURCE_DIR}/fuzz/run_fuzzer.sh ${PROJECT_BINARY_DIR}/fuzz/${target}
                     ${CLEANMAP_FUZZ_SECONDS})
    set_tests_properties(${target} PROPERTIES LABELS fuzz TIMEOUT 300)
  endforeach()
endif()
