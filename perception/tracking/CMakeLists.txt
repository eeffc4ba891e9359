add_library(cleanmap_perception_tracking STATIC chain_joining.cc clear_mot.cc identity_score.cc
            people_tracker.cc reidentification.cc reorder_buffer.cc
            track_duplicates.cc track_filters.cc track_stitching.cc trajectory_labels.cc)
target_include_directories(cleanmap_perception_tracking PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cleanmap_perception_tracking PUBLIC Eigen3::Eigen cleanmap_geometry
                      PRIVATE cleanmap_warnings)

if(CLEANMAP_BUILD_TESTS)
  cleanmap_test(perception_tracking_test
    SOURCES clear_mot_test.cc identity_score_test.cc track_filters_test.cc people_tracker_test.cc
            reidentification_test.cc reorder_buffer_test.cc track_duplicates_test.cc track_stitching_test.cc trajectory_labels_test.cc
    LIBS cleanmap_perception_tracking)
endif()
