# The simulator's world: site layouts, people, the VLP-16 ray-cast and floor RGB-D frames.
add_library(cleanmap_sim STATIC crowd.cc crowd_space.cc detector_eval.cc forward_camera.cc rgbd_eval.cc laser_sim.cc lidar_sim.cc mission_simulator.cc
  dirt_map_eval.cc
  people_eval.cc
  ray_cast.cc
  site_layout.cc)
target_include_directories(cleanmap_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cleanmap_sim
  PUBLIC Eigen3::Eigen cleanmap_missionlog cleanmap_maps cleanmap_perception_lidar cleanmap_perception_laser
         cleanmap_perception_floor cleanmap_perception_rgbd cleanmap_perception_tracking
  PRIVATE date::date-tz cleanmap_warnings)

if(CLEANMAP_BUILD_TESTS)
  cleanmap_test(sim_test SOURCES crowd_test.cc crowd_space_test.cc forward_camera_test.cc laser_sim_test.cc lidar_sim_test.cc people_eval_test.cc
    LIBS cleanmap_sim)
endif()
