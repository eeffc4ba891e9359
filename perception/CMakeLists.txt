# One static library per sensor pipeline; `cleanmap_perception` bundles them for the server.
add_subdirectory(floor)
add_subdirectory(laser)
add_subdirectory(lidar)
add_subdirectory(rgbd)
add_subdirectory(tracking)

add_library(cleanmap_perception INTERFACE)
target_link_libraries(cleanmap_perception INTERFACE cleanmap_perception_floor
                                                    cleanmap_perception_laser
                                                    cleanmap_perception_lidar
                                                    cleanmap_perception_rgbd
                                                    cleanmap_perception_tracking)
