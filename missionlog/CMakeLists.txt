# The mission-log folder format (docs/mission_log.md) and the CSV tables it and the import
# commands read. Below pipeline/: replay reads logs, the simulator writes them.
add_library(cleanmap_missionlog STATIC csv_table.cc mission_files.cc mission_log.cc
  mission_log_recording.cc)
target_include_directories(cleanmap_missionlog PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cleanmap_missionlog
  PUBLIC cleanmap_mapstore cleanmap_geometry cleanmap_perception_laser
         cleanmap_perception_floor cleanmap_perception_lidar
  PRIVATE nlohmann_json::nlohmann_json cleanmap_common cleanmap_warnings)

if(CLEANMAP_BUILD_TESTS)
  cleanmap_test(missionlog_test SOURCES csv_table_test.cc mission_files_test.cc mission_log_test.cc
                LIBS cleanmap_missionlog)
endif()
