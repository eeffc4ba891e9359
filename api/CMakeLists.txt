# The OpenAPI document is compiled in, so the binary always serves the spec it was built with.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/openapi.yaml CLEANMAP_OPENAPI_YAML)
configure_file(openapi_spec.cc.in ${CMAKE_CURRENT_BINARY_DIR}/openapi_spec.cc @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS openapi.yaml)

add_library(cleanmap_api STATIC
  api_context.cc
  access_log.cc
  api_types.cc
  problem_types.cc
  auth.cc
  floor_image_routes.cc floor_routes.cc floor_upload.cc laser_routes.cc privacy_routes.cc rgbd_routes.cc rgbd_upload.cc report_html.cc report_json.cc report_map.cc
  report_routes.cc site_locale.cc
  heatmap_png.cc
  icalendar.cc
  png_writer.cc
  connection_loop.cc
  request_framer.cc
  http_server.cc
  httplib_request.cc
  json_body.cc
  layer_routes.cc
  metrics.cc
  multipart.cc
  model_routes.cc
  perception_routes.cc
  router.cc
  routes.cc
  schedule_routes.cc
  service_routes.cc
  site_routes.cc
  static_map_routes.cc
  tracking_routes.cc
  zone_routes.cc
  ${CMAKE_CURRENT_BINARY_DIR}/openapi_spec.cc)
target_include_directories(cleanmap_api PUBLIC ${PROJECT_SOURCE_DIR})
# cleanmap_build_info: the version, and the commit the build tree was configured from.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE CLEANMAP_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT CLEANMAP_GIT_COMMIT)
  set(CLEANMAP_GIT_COMMIT unknown)
endif()
set_source_files_properties(metrics.cc PROPERTIES COMPILE_DEFINITIONS
  "CLEANMAP_VERSION=\"${PROJECT_VERSION}\";CLEANMAP_GIT_COMMIT=\"${CLEANMAP_GIT_COMMIT}\"")
target_link_libraries(cleanmap_api
  PUBLIC cleanmap_mapstore cleanmap_planning cleanmap_pipeline cleanmap_perception_lidar cleanmap_perception_floor
         cleanmap_perception_laser cleanmap_geometry
         nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::HTTPLIB OpenSSL::Crypto ZLIB::ZLIB opencv_core opencv_imgproc date::date-tz
          Threads::Threads cleanmap_warnings)
target_include_directories(cleanmap_api SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

if(CLEANMAP_BUILD_TESTS)
  cleanmap_test(api_test
    SOURCES heatmap_png_test.cc png_writer_test.cc router_test.cc routes_test.cc auth_test.cc
            multipart_test.cc json_body_test.cc request_framer_test.cc connection_loop_test.cc
            api_context_test.cc problem_types_test.cc access_log_test.cc icalendar_test.cc report_html_test.cc
            report_json_test.cc report_map_test.cc site_locale_test.cc
    LIBS cleanmap_api opencv_core opencv_imgcodecs yaml-cpp)
  target_include_directories(api_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()
