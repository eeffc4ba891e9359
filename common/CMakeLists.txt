# Errors, the clock, RFC 3339 times, temporary folders: what every other library may use.
# Depends on nothing of the project.
add_library(cleanmap_common STATIC clock.cc heap_tuning.cc input_files.cc progress.cc time_format.cc)
target_include_directories(cleanmap_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cleanmap_common PRIVATE cleanmap_warnings)

if(CLEANMAP_BUILD_TESTS)
  cleanmap_test(common_test SOURCES clock_test.cc input_files_test.cc time_format_test.cc
                LIBS cleanmap_common)
endif()
