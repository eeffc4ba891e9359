add_library(cleanmap_perception_lidar STATIC
  background.cc
  cloud_io.cc
  pcd_parser.cc
  cluster_features.cc
  detection_eval.cc
  detection_json.cc
  human_detector.cc
  lidar_types.cc
  ground_removal.cc
  ring_clustering.cc
  svm_classifier.cc
  svm_training.cc)
target_include_directories(cleanmap_perception_lidar PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(cleanmap_perception_lidar SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(cleanmap_perception_lidar
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES} libsvm::libsvm cleanmap_common cleanmap_warnings)

if(CLEANMAP_BUILD_TESTS)
  cleanmap_test(perception_lidar_test
    SOURCES background_test.cc cloud_io_test.cc cluster_features_test.cc ground_removal_test.cc
            human_detector_test.cc ring_clustering_test.cc
            svm_classifier_test.cc svm_training_test.cc detection_eval_test.cc
    LIBS cleanmap_perception_lidar cleanmap_sim ${PCL_COMMON_LIBRARIES} ${PCL_SEARCH_LIBRARIES}
         ${PCL_KDTREE_LIBRARIES} ${PCL_SEGMENTATION_LIBRARIES} ${PCL_IO_LIBRARIES})
  target_include_directories(perception_lidar_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
endif()
