# Positions, planar poses, sensor mounts and frames, grid geometry and cell indices.
add_library(cleanmap_geometry STATIC frames.cc grid_geometry.cc pose.cc)
target_include_directories(cleanmap_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cleanmap_geometry PUBLIC Eigen3::Eigen cleanmap_common
                      PRIVATE cleanmap_warnings)

if(CLEANMAP_BUILD_TESTS)
  cleanmap_test(geometry_test SOURCES frames_test.cc grid_geometry_test.cc pose_test.cc LIBS cleanmap_geometry)
endif()
