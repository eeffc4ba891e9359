add_library(cleanmap_pipeline STATIC frame_ingest.cc leg_detections.cc lidar_models.cc rgbd_detections.cc
  mission_tracking.cc mission_writer.cc online_learning.cc replay.cc static_map_updater.cc)
target_include_directories(cleanmap_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cleanmap_pipeline
  PUBLIC cleanmap_mapstore cleanmap_missionlog cleanmap_perception_floor
         cleanmap_perception_laser cleanmap_perception_lidar cleanmap_perception_rgbd
         cleanmap_perception_tracking
  PRIVATE nlohmann_json::nlohmann_json cleanmap_warnings)

if(CLEANMAP_BUILD_TESTS)
  cleanmap_test(pipeline_test
    SOURCES mission_tracking_test.cc online_learning_test.cc
    LIBS cleanmap_pipeline)
endif()
