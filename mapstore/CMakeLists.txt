# SQLite (embedded) or PostgreSQL (fleets) persistence of sites, missions, layers, zones, tokens, models and static maps.
add_library(cleanmap_mapstore STATIC backup.cc layer_queries.cc layer_repository.cc map_store.cc
  map_store_missions.cc mission_repository.cc model_repository.cc postgres_db.cc postgres_schema.cc
  sample_repository.cc schema.cc
  site_repository.cc floor_image_repository.cc sqlite_db.cc static_map_repository.cc token_repository.cc token_watch.cc zone_repository.cc
  zone_sums_repository.cc)
target_include_directories(cleanmap_mapstore PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cleanmap_mapstore PUBLIC cleanmap_maps cleanmap_geometry cleanmap_common
                      PRIVATE SQLite::SQLite3 PostgreSQL::PostgreSQL ZLIB::ZLIB cleanmap_warnings)

if(CLEANMAP_BUILD_TESTS)
  # The whole suite runs on SQLite and again on PostgreSQL (postgres.*), but for the tests of
  # SQLite's own files and the PostgreSQL-only ones (several servers on one database).
  cleanmap_test(mapstore_test
    SOURCES map_store_test.cc concurrent_missions_test.cc postgres_store_test.cc
    LIBS cleanmap_mapstore SQLite::SQLite3 PostgreSQL::PostgreSQL
    POSTGRES SQLITE_ONLY "SqliteFileTest.*" POSTGRES_ONLY "PostgresStoreTest.*")
endif()
