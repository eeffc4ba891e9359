add_library(cleanmap_mapstore STATIC
  backup.cc
  cell_presence.cc
  dirt_filter.cc
  fremen.cc
  grid_geometry.cc
  human_layers.cc
  layers.cc
  local_time.cc
  map_store.cc
  map_store_cells.cc
  map_store_models.cc
  map_store_static_map.cc
  mission_report.cc
  planner.cc
  schedule.cc
  schema.cc
  static_map.cc
  sqlite_db.cc
  tiled_layer.cc
  time_format.cc
  time_slots.cc
  visibility.cc
  zone_cells.cc)
target_include_directories(cleanmap_mapstore PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cleanmap_mapstore PUBLIC Eigen3::Eigen
                      PRIVATE SQLite::SQLite3 ZLIB::ZLIB date::date-tz octomap::octomap
                      cleanmap_warnings)

if(CLEANMAP_BUILD_TESTS)
  cleanmap_test(mapstore_test
    SOURCES cell_presence_test.cc dirt_filter_test.cc fremen_test.cc schedule_test.cc grid_geometry_test.cc human_layers_test.cc map_store_test.cc planner_test.cc zone_cells_test.cc
            tiled_layer_test.cc time_format_test.cc time_slots_test.cc visibility_test.cc
    LIBS cleanmap_mapstore SQLite::SQLite3)
endif()
