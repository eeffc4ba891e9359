# Benchmarks: Google Benchmark executables; scripts/bench.sh runs them and writes JSON results.
# bench/http_bench.sh drives the running server with wrk.
add_executable(mapstore_bench mapstore_bench.cc)
target_link_libraries(mapstore_bench PRIVATE cleanmap_mapstore benchmark::benchmark cleanmap_warnings)

add_executable(api_bench api_bench.cc)
target_link_libraries(api_bench PRIVATE cleanmap_api benchmark::benchmark cleanmap_warnings)

add_executable(lidar_bench lidar_bench.cc)
target_include_directories(lidar_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(lidar_bench PRIVATE cleanmap_perception_lidar cleanmap_sim benchmark::benchmark
                      ${PCL_SEARCH_LIBRARIES} ${PCL_KDTREE_LIBRARIES} ${PCL_SEGMENTATION_LIBRARIES}
                      cleanmap_warnings)

add_executable(tracking_bench tracking_bench.cc)
target_link_libraries(tracking_bench PRIVATE cleanmap_perception_tracking cleanmap_server
                      benchmark::benchmark cleanmap_warnings)

add_executable(rgbd_bench rgbd_bench.cc)
target_include_directories(rgbd_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(rgbd_bench PRIVATE cleanmap_perception_rgbd benchmark::benchmark
                      ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES} cleanmap_warnings)

add_executable(floor_bench floor_bench.cc)
target_link_libraries(floor_bench PRIVATE cleanmap_perception_floor cleanmap_common
                      benchmark::benchmark cleanmap_warnings)

add_executable(planning_bench planning_bench.cc)
target_link_libraries(planning_bench PRIVATE cleanmap_planning benchmark::benchmark
                      cleanmap_warnings)

# What a site's history costs: mission end, planning answers and memory at 50-3000 missions
# (prints a table; not Google Benchmark).
add_executable(history_bench history_bench.cc)
target_link_libraries(history_bench PRIVATE cleanmap_planning cleanmap_warnings)

# Slow clients and mixed load against the real server (prints its figures; not Google Benchmark).
add_executable(load_bench load_bench.cc)
target_link_libraries(load_bench PRIVATE cleanmap_api cleanmap_mapstore PkgConfig::HTTPLIB
                      cleanmap_warnings)
add_dependencies(load_bench cleanmap)

# A simulated fleet on two servers sharing one PostgreSQL database (prints its figures).
add_executable(fleet_bench fleet_bench.cc)
target_link_libraries(fleet_bench PRIVATE cleanmap_api cleanmap_mapstore PkgConfig::HTTPLIB
                      PostgreSQL::PostgreSQL cleanmap_warnings)
add_dependencies(fleet_bench cleanmap)

# Dirt detection accuracy on the generated floor set (prints a table; not Google Benchmark).
add_executable(dirt_accuracy dirt_accuracy.cc)
target_link_libraries(dirt_accuracy PRIVATE cleanmap_perception_floor cleanmap_sim cleanmap_warnings)

# Replay from ROS 1 bags against the mission log of the same mission, and VLP-16 decoding
# (prints a table; not Google Benchmark).
add_executable(recordings_bench recordings_bench.cc)
target_link_libraries(recordings_bench PRIVATE cleanmap_recordings cleanmap_pipeline cleanmap_sim
                      cleanmap_warnings)
