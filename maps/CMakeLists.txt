# The map layers as pure computation: slots, tiles, human layers, dirt filter, visibility,
# OctoMap occupancy, zones' cells, and a mission's data -> its per-slot contribution.
add_library(cleanmap_maps STATIC dirt_filter.cc human_layers.cc layers.cc local_time.cc
  mission_contribution.cc presence_moments.cc static_map.cc tiled_layer.cc time_slots.cc track_fusion.cc visibility.cc weekly_hours.cc
  zone_cells.cc zone_presence.cc)
target_include_directories(cleanmap_maps PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cleanmap_maps PUBLIC Eigen3::Eigen cleanmap_geometry cleanmap_common
                      PRIVATE ZLIB::ZLIB date::date-tz octomap::octomap cleanmap_warnings)

if(CLEANMAP_BUILD_TESTS)
  cleanmap_test(maps_test
    SOURCES dirt_filter_test.cc human_layers_test.cc static_map_test.cc tiled_layer_test.cc
            local_time_test.cc presence_moments_test.cc time_slots_test.cc track_fusion_test.cc
            visibility_test.cc weekly_hours_test.cc zone_cells_test.cc
    LIBS cleanmap_maps)
endif()
