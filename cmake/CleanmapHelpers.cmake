# cleanmap_test(NAME SOURCES... LIBS...): one GoogleTest executable registered with CTest.
# Tests run from the project root so that ../shared/data/... resolves as the guide says.
# COST: how long the tests take, relative; CTest starts costly tests first, so that a long one
# does not start last and run alone while the other core idles.
function(cleanmap_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT;COST" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main cleanmap_warnings)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  if(NOT ARG_COST)
    set(ARG_COST 0)
  endif()
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS ${ARG_LABELS} COST ${ARG_COST}
               ENVIRONMENT "CLEANMAP_BINARY_DIR=${PROJECT_BINARY_DIR};CLEANMAP_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    DISCOVERY_TIMEOUT 60)
endfunction()
