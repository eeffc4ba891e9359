# The forward RGB-D camera: legs from coloured clouds (PCL only in the .cc files).
add_library(cleanmap_perception_rgbd STATIC leg_detector.cc voxel_clusters.cc)
target_include_directories(cleanmap_perception_rgbd PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(cleanmap_perception_rgbd SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(cleanmap_perception_rgbd
  PUBLIC Eigen3::Eigen
  # PCL's segmentation module links libpcl_ml, whose own copy of libsvm's symbols shadows
  # libsvm's in a binary that also has the lidar's SVM (leaks under the sanitizers): until the
  # pipeline takes RGB-D frames and this is sorted out, the server does not link this library.
  # (Calling sample_consensus directly instead hands Eigen vectors between PCL's allocator and
  # ours, which the sanitizers report as a mismatched free.)
  PRIVATE ${PCL_COMMON_LIBRARIES} ${PCL_SEGMENTATION_LIBRARIES} ${PCL_SAMPLE_CONSENSUS_LIBRARIES}
          cleanmap_warnings)

if(CLEANMAP_BUILD_TESTS)
  cleanmap_test(perception_rgbd_test
    SOURCES leg_detector_test.cc voxel_clusters_test.cc
    LIBS cleanmap_perception_rgbd ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES})
  target_include_directories(perception_rgbd_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
endif()
