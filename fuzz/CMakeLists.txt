# libFuzzer targets for every parser of outside bytes that builds without PCL/OpenCV, compiled by
# clang with AddressSanitizer and UndefinedBehaviorSanitizer. Built by the main project as an
# external project (clang is not the main compiler); run bounded by CTest (label fuzz) through
# fuzz/run_fuzzer.sh, or longer by hand: scripts/fuzz.sh SECONDS.
cmake_minimum_required(VERSION 3.20)
project(cleanmap_fuzz CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)

find_package(ZLIB REQUIRED)
find_package(nlohmann_json REQUIRED)
find_library(DATE_TZ date-tz REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)

set(SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_compile_options(-O1 -g ${SANITIZE} -fsanitize=fuzzer-no-link -DUSE_OS_TZDB=1)
add_link_options(${SANITIZE})

# The parsers under test, instrumented for coverage.
add_library(fuzzed_parsers STATIC
  ${ROOT}/common/input_files.cc
  ${ROOT}/common/time_format.cc
  ${ROOT}/maps/local_time.cc
  ${ROOT}/maps/time_slots.cc
  ${ROOT}/maps/weekly_hours.cc
  ${ROOT}/maps/tiled_layer.cc
  ${ROOT}/api/json_body.cc
  ${ROOT}/api/api_types.cc
  ${ROOT}/api/problem_types.cc
  ${ROOT}/missionlog/csv_table.cc
  ${ROOT}/perception/laser/scan_csv.cc)
target_include_directories(fuzzed_parsers PUBLIC ${ROOT})
target_link_libraries(fuzzed_parsers PUBLIC ZLIB::ZLIB nlohmann_json::nlohmann_json ${DATE_TZ}
                      Eigen3::Eigen)

foreach(target fuzz_time_strings fuzz_json_bodies fuzz_stored_blobs fuzz_csv_imports)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE fuzzed_parsers -fsanitize=fuzzer)
endforeach()

# Images: our code instrumented, OpenCV's decoders as shipped.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(fuzz_clouds fuzz_clouds.cc ${ROOT}/common/input_files.cc ${ROOT}/perception/lidar/cloud_io.cc
               ${ROOT}/perception/lidar/pcd_parser.cc)
target_include_directories(fuzz_clouds PRIVATE ${ROOT})
target_link_libraries(fuzz_clouds PRIVATE Eigen3::Eigen -fsanitize=fuzzer)
add_executable(fuzz_images fuzz_images.cc ${ROOT}/common/input_files.cc
               ${ROOT}/perception/floor/image_io.cc)
target_include_directories(fuzz_images PRIVATE ${ROOT})
target_link_libraries(fuzz_images PRIVATE opencv_core opencv_imgproc opencv_imgcodecs Eigen3::Eigen
                      -fsanitize=fuzzer)

# Frame uploads: our multipart parser and the camera routes' frame parsers.
add_executable(fuzz_frame_uploads fuzz_frame_uploads.cc ${ROOT}/api/multipart.cc
               ${ROOT}/api/floor_upload.cc ${ROOT}/api/rgbd_upload.cc
               ${ROOT}/perception/floor/image_io.cc)
target_link_libraries(fuzz_frame_uploads PRIVATE fuzzed_parsers opencv_core opencv_imgproc
                      opencv_imgcodecs -fsanitize=fuzzer)

add_executable(fuzz_mission_logs fuzz_mission_logs.cc ${ROOT}/missionlog/mission_log.cc)
target_link_libraries(fuzz_mission_logs PRIVATE fuzzed_parsers -fsanitize=fuzzer)
