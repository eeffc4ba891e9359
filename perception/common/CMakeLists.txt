add_library(cleanmap_perception_common STATIC frames.cc)
target_include_directories(cleanmap_perception_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cleanmap_perception_common PUBLIC Eigen3::Eigen PRIVATE cleanmap_warnings)

if(CLEANMAP_BUILD_TESTS)
  cleanmap_test(perception_common_test SOURCES frames_test.cc LIBS cleanmap_perception_common)
endif()
