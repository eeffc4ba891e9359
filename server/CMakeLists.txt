add_library(cleanmap_server STATIC
  backup_commands.cc cli.cc command_line.cc data_paths.cc demo_data.cc floor_commands.cc
  raw_data_retention.cc rgbd_commands.cc
  laser_commands.cc lidar_commands.cc map_commands.cc planning_commands.cc replay_commands.cc
  serve.cc server_config.cc sim_commands.cc site_commands.cc store_options.cc token_commands.cc
  tracking_commands.cc)
target_include_directories(cleanmap_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cleanmap_server PUBLIC cleanmap_api cleanmap_mapstore cleanmap_perception
                      cleanmap_sim cleanmap_missionlog cleanmap_recordings
                      PRIVATE nlohmann_json::nlohmann_json date::date-tz Threads::Threads
                      CLI11::CLI11 cleanmap_warnings)
# `cleanmap --version` prints the project's version.
set_source_files_properties(cli.cc PROPERTIES COMPILE_DEFINITIONS
  "CLEANMAP_VERSION=\"${PROJECT_VERSION}\"")

# Only this file knows where the source tree is: other objects stay the same in every clone.
include(GNUInstallDirs)
set_source_files_properties(data_paths.cc PROPERTIES COMPILE_DEFINITIONS
  "CLEANMAP_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";CLEANMAP_INSTALL_DATADIR=\"${CMAKE_INSTALL_DATADIR}/cleanmap\"")

add_executable(cleanmap cleanmap_main.cc)
target_link_libraries(cleanmap PRIVATE cleanmap_server cleanmap_warnings)

# cmake --install BUILD [--prefix P]: P/bin/cleanmap, and under P/share/cleanmap the tablet page
# (web/), the shipped models with their NOTICE files (data/models/) and the demo data.
install(TARGETS cleanmap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/web/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cleanmap/web)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/models ${PROJECT_SOURCE_DIR}/data/demo
        DESTINATION ${CMAKE_INSTALL_DATADIR}/cleanmap/data)

if(CLEANMAP_BUILD_TESTS)
  cleanmap_test(server_test SOURCES cli_test.cc raw_data_retention_test.cc server_config_test.cc
                LIBS cleanmap_server nlohmann_json::nlohmann_json)
  target_compile_definitions(server_test PRIVATE CLEANMAP_TEST_VERSION="${PROJECT_VERSION}")
endif()
