# The forward RGB-D camera: upper bodies from depth, legs from coloured clouds. No PCL here (see
# ground_plane.h for why); OpenCV only in the .cc files.
add_library(cleanmap_perception_rgbd STATIC
  ground_plane.cc leg_detector.cc rgbd_json.cc rgbd_people.cc upper_body_detector.cc
  voxel_clusters.cc)
target_include_directories(cleanmap_perception_rgbd PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(cleanmap_perception_rgbd SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(cleanmap_perception_rgbd
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json cleanmap_perception_floor
  PRIVATE opencv_core opencv_imgproc cleanmap_common cleanmap_warnings)

if(CLEANMAP_BUILD_TESTS)
  cleanmap_test(perception_rgbd_test
    SOURCES ground_plane_test.cc leg_detector_test.cc upper_body_detector_test.cc
            voxel_clusters_test.cc
    LIBS cleanmap_perception_rgbd ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES})
  target_include_directories(perception_rgbd_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
endif()
