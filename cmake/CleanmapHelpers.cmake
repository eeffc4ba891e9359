# cleanmap_test(NAME SOURCES... LIBS...): one GoogleTest executable registered with CTest.
# Tests run from the project root so that ../shared/data/... resolves as the guide says.
# COST: how long the tests take, relative; CTest starts costly tests first, so that a long one
# does not start last and run alone while the other core idles.
# POSTGRES: the suite runs a second time, as postgres.<Suite>.<Test>, with CLEANMAP_TEST_POSTGRES
# naming the throwaway cluster of the "postgres" fixture (tests/testing/test_database.h).
# SQLITE_ONLY / POSTGRES_ONLY: gtest patterns (a:b) of tests left out of the other copy.

# The throwaway PostgreSQL cluster (scripts/pg-cluster.sh), one per build tree, under /tmp so
# that its user can reach the socket whatever folder the checkout is in.
string(MD5 cleanmap_build_hash "${PROJECT_BINARY_DIR}")
string(SUBSTRING "${cleanmap_build_hash}" 0 12 cleanmap_build_hash)
set(CLEANMAP_PG_DIR "/tmp/cleanmap-pg-${cleanmap_build_hash}")
string(REPLACE "/" "%2F" cleanmap_pg_host "${CLEANMAP_PG_DIR}")
set(CLEANMAP_TEST_POSTGRES "postgresql://cleanmap@${cleanmap_pg_host}")

function(cleanmap_postgres_fixture)
  add_test(NAME PostgresCluster.Start
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/pg-cluster.sh start ${CLEANMAP_PG_DIR})
  add_test(NAME PostgresCluster.Stop
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/pg-cluster.sh stop ${CLEANMAP_PG_DIR})
  set_tests_properties(PostgresCluster.Start PROPERTIES FIXTURES_SETUP postgres TIMEOUT 120)
  set_tests_properties(PostgresCluster.Stop PROPERTIES FIXTURES_CLEANUP postgres TIMEOUT 120)
endfunction()

function(cleanmap_test name)
  cmake_parse_arguments(ARG "POSTGRES" "TIMEOUT;COST;SQLITE_ONLY;POSTGRES_ONLY"
                        "SOURCES;LIBS;LABELS" ${ARGN})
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
  set(env "CLEANMAP_BINARY_DIR=${PROJECT_BINARY_DIR};CLEANMAP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  set(sqlite_filter "*")
  if(ARG_POSTGRES_ONLY)
    set(sqlite_filter "*-${ARG_POSTGRES_ONLY}")
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    TEST_FILTER "${sqlite_filter}"
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS ${ARG_LABELS} COST ${ARG_COST}
               ENVIRONMENT "${env}"
    DISCOVERY_TIMEOUT 60)
  if(ARG_POSTGRES)
    set(postgres_filter "*")
    if(ARG_SQLITE_ONLY)
      set(postgres_filter "*-${ARG_SQLITE_ONLY}")
    endif()
    gtest_discover_tests(${name}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
      TEST_PREFIX "postgres."
      TEST_FILTER "${postgres_filter}"
      # ENVIRONMENT last: its list is split into separate arguments on the way to CTest.
      PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS postgres COST ${ARG_COST}
                 FIXTURES_REQUIRED postgres
                 ENVIRONMENT_MODIFICATION "CLEANMAP_TEST_POSTGRES=set:${CLEANMAP_TEST_POSTGRES}"
                 ENVIRONMENT "${env}"
      DISCOVERY_TIMEOUT 60)
  endif()
endfunction()
