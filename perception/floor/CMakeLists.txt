add_library(cleanmap_perception_floor STATIC
  diagonal_gmm.cc
  dirt_detector.cc
  dirt_reference.cc
  dirt_eval.cc
  floor_appearance.cc
  floor_json.cc
  floor_model.cc
  floor_objects.cc
  floor_pipeline.cc
  image_io.cc)
target_include_directories(cleanmap_perception_floor PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(cleanmap_perception_floor SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(cleanmap_perception_floor
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json cleanmap_geometry
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs cleanmap_common cleanmap_warnings)
# The per-pixel loops over whole images (mixture scoring, heights, features, box sums) are
# written to run in SIMD: -O3 vectorises them (-O2 only loops whose trip count it knows), and
# without errno a square root needs no branch. Neither changes a result: no -ffast-math.
target_compile_options(cleanmap_perception_floor PRIVATE -O3 -fno-math-errno)

if(CLEANMAP_BUILD_TESTS)
  cleanmap_test(perception_floor_test
    SOURCES diagonal_gmm_test.cc floor_appearance_test.cc floor_model_test.cc
            floor_pipeline_test.cc dirt_eval_test.cc image_io_test.cc
    LIBS cleanmap_perception_floor opencv_core opencv_imgcodecs opencv_ml)
  target_include_directories(perception_floor_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()
