add_library(cleanmap_perception_laser STATIC
  leg_classifier.cc
  leg_detector.cc
  leg_features.cc
  leg_training.cc
  scan_csv.cc)
target_include_directories(cleanmap_perception_laser PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(cleanmap_perception_laser SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(cleanmap_perception_laser
  PUBLIC Eigen3::Eigen
  PRIVATE opencv_core opencv_ml cleanmap_common cleanmap_warnings)

if(CLEANMAP_BUILD_TESTS)
  cleanmap_test(perception_laser_test
    SOURCES leg_detector_test.cc scan_csv_test.cc
    LIBS cleanmap_perception_laser)
endif()
