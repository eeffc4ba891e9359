# SQLite persistence of sites, missions, layers, zones, tokens, models and static maps.
add_library(cleanmap_mapstore STATIC backup.cc map_store.cc map_store_models.cc
  map_store_static_map.cc schema.cc sqlite_db.cc)
target_include_directories(cleanmap_mapstore PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cleanmap_mapstore PUBLIC cleanmap_maps cleanmap_geometry cleanmap_common
                      PRIVATE SQLite::SQLite3 ZLIB::ZLIB cleanmap_warnings)

if(CLEANMAP_BUILD_TESTS)
  cleanmap_test(mapstore_test SOURCES map_store_test.cc LIBS cleanmap_mapstore SQLite::SQLite3)
endif()
