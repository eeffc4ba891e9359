# Presence models (FreMEn, per cell, per zone), when/where-to-clean, schedules, mission reports.
add_library(cleanmap_planning STATIC cell_presence.cc cell_presence_layers.cc fremen.cc
  mission_report.cc planner.cc schedule.cc slot_pools.cc)
target_include_directories(cleanmap_planning PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cleanmap_planning PUBLIC cleanmap_mapstore cleanmap_maps
                      PRIVATE cleanmap_warnings)

if(CLEANMAP_BUILD_TESTS)
  cleanmap_test(planning_test
    SOURCES cell_presence_test.cc cell_presence_layers_test.cc fremen_test.cc planner_test.cc
            mission_report_test.cc schedule_test.cc slot_pools_test.cc
    LIBS cleanmap_planning)
endif()
