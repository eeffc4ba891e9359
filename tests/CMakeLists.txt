# Integration tests: real data from ../shared/data, real child processes, the real binary.
# The map-store suites run on SQLite and on PostgreSQL (postgres.*); backup and restore copy
# SQLite files only, and two servers share a database only on PostgreSQL.
cleanmap_test(mapstore_integration_test
  SOURCES mapstore/trajectory_import_test.cc mapstore/crash_safety_test.cc
          mapstore/shared_database_test.cc
  LIBS cleanmap_server cleanmap_mapstore PostgreSQL::PostgreSQL PkgConfig::HTTPLIB
  LABELS integration
  TIMEOUT 600
  POSTGRES SQLITE_ONLY "CrashSafetyTest.OnlineBackupWhileWritingAndRestore"
  POSTGRES_ONLY "SharedDatabaseTest.*")
add_dependencies(mapstore_integration_test cleanmap)

cleanmap_test(server_integration_test
  SOURCES api/server_integration_test.cc
  LIBS cleanmap_api cleanmap_mapstore PkgConfig::HTTPLIB
  LABELS integration
  TIMEOUT 600)
add_dependencies(server_integration_test cleanmap)

cleanmap_test(perception_integration_test
  SOURCES perception/train_eval_test.cc
  LIBS cleanmap_server cleanmap_perception_lidar
  LABELS integration)

cleanmap_test(tracking_integration_test
  SOURCES perception/tracking_mota_test.cc
  LIBS cleanmap_server cleanmap_perception_tracking
  LABELS integration)

cleanmap_test(pipeline_integration_test
  SOURCES pipeline/online_learning_scene_test.cc pipeline/live_replay_equivalence_test.cc
          pipeline/sensor_fusion_test.cc
  LIBS cleanmap_server cleanmap_pipeline cleanmap_perception_lidar cleanmap_sim
  LABELS integration
  TIMEOUT 600
  COST 60)

cleanmap_test(bag_replay_test
  SOURCES pipeline/bag_replay_test.cc
  LIBS cleanmap_server cleanmap_recordings cleanmap_pipeline cleanmap_sim nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 600
  COST 20)

cleanmap_test(floor_integration_test
  SOURCES perception/floor_dirt_map_test.cc perception/floor_cli_test.cc
          perception/rgbd_cli_test.cc
  LIBS cleanmap_server cleanmap_perception_floor cleanmap_mapstore ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES}
  LABELS integration)
target_include_directories(floor_integration_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

cleanmap_test(sim_integration_test
  SOURCES sim/sim_replay_test.cc sim/replay_kill_test.cc
  LIBS cleanmap_server opencv_core opencv_imgcodecs
  LABELS integration
  TIMEOUT 900
  COST 100)
target_include_directories(sim_integration_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
add_dependencies(sim_integration_test cleanmap)

cleanmap_test(planning_integration_test
  SOURCES planning/presence_models_test.cc
  LIBS cleanmap_server cleanmap_sim
  LABELS integration
  TIMEOUT 600
  COST 50)

cleanmap_test(web_browser_test
  SOURCES web/tablet_browser_test.cc
  LIBS cleanmap_api cleanmap_mapstore cleanmap_sim
  LABELS integration
  TIMEOUT 300)
add_dependencies(web_browser_test cleanmap)

# The real server against api/openapi.yaml: tests/web/contract.mjs calls every operation and
# validates each answer (Node.js with the packages of tests/web/package.json).
cleanmap_test(api_contract_test
  SOURCES web/api_contract_test.cc
  LIBS cleanmap_api cleanmap_mapstore
  LABELS integration
  TIMEOUT 300)
add_dependencies(api_contract_test cleanmap)

cleanmap_test(faults_integration_test
  SOURCES api/faults_test.cc
  LIBS cleanmap_api cleanmap_mapstore PkgConfig::HTTPLIB SQLite::SQLite3
  LABELS integration
  TIMEOUT 300)
add_dependencies(faults_integration_test cleanmap)

# The adversarial probe of the server (issue 19): every attack against the real binary, with 500
# slow connections hanging on it. Its latency and memory bounds are the release server's; under
# the sanitizers (several times the CPU and memory per request) they are scaled.
cleanmap_test(attack_integration_test
  SOURCES api/attack_test.cc
  LIBS cleanmap_api cleanmap_mapstore PkgConfig::HTTPLIB ZLIB::ZLIB
  LABELS integration
  TIMEOUT 600)
add_dependencies(attack_integration_test cleanmap)
if(CLEANMAP_SANITIZE)
  target_compile_definitions(attack_integration_test PRIVATE CLEANMAP_SANITIZED)
endif()

# The include rule of docs/layering.md over every source file; -V prints the folder graph.
cleanmap_test(layering_test SOURCES layering_test.cc)

# cmake --install into a temporary prefix; the installed server runs from there.
add_test(NAME InstallTest.InstalledServerRunsFromAnyFolder
         COMMAND ${PROJECT_SOURCE_DIR}/tests/install_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(InstallTest.InstalledServerRunsFromAnyFolder PROPERTIES
                     LABELS integration TIMEOUT 120)

# What the forward camera's colour leaves behind: nothing (docs/privacy.md).
cleanmap_test(privacy_integration_test
  SOURCES api/privacy_test.cc
  LIBS cleanmap_server cleanmap_sim
  LABELS integration)
