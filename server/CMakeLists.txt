add_library(cleanmap_server STATIC cli.cc command_line.cc csv_table.cc demo_data.cc floor_commands.cc
  backup_commands.cc laser_commands.cc map_commands.cc mission_files.cc mission_log.cc planning_commands.cc replay.cc serve.cc server_config.cc simulate.cc)
target_include_directories(cleanmap_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cleanmap_server PUBLIC cleanmap_api cleanmap_mapstore cleanmap_perception
                      cleanmap_sim
                      PRIVATE nlohmann_json::nlohmann_json date::date-tz Threads::Threads
                      cleanmap_warnings)

add_executable(cleanmap cleanmap_main.cc)
target_link_libraries(cleanmap PRIVATE cleanmap_server cleanmap_warnings)

if(CLEANMAP_BUILD_TESTS)
  cleanmap_test(server_test SOURCES csv_table_test.cc mission_files_test.cc mission_log_test.cc
                cli_test.cc server_config_test.cc
                LIBS cleanmap_server)
endif()
