add_library(cleanmap_api STATIC heatmap_png.cc)
target_include_directories(cleanmap_api PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cleanmap_api PUBLIC cleanmap_mapstore
                      PRIVATE opencv_core opencv_imgproc opencv_imgcodecs cleanmap_warnings)
target_include_directories(cleanmap_api SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

if(CLEANMAP_BUILD_TESTS)
  cleanmap_test(api_test SOURCES heatmap_png_test.cc LIBS cleanmap_api opencv_core opencv_imgcodecs)
  target_include_directories(api_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()
