# All third-party dependencies, from Debian 12 packages (scripts/install-deps.sh installs them).
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(PostgreSQL 15 REQUIRED)  # libpq, for stores shared by several servers
find_package(ZLIB REQUIRED)
find_package(date CONFIG REQUIRED)  # Howard Hinnant's date/tz, built against the OS tzdb
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 CONFIG REQUIRED)  # the command line (server/cli.cc)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs ml)
find_package(octomap REQUIRED)
# PCL: only the modules the lidar pipeline uses (each extra module drags in more of VTK).
find_package(PCL 1.13 REQUIRED COMPONENTS common io kdtree search segmentation filters features)
find_package(PkgConfig REQUIRED)
find_package(OpenSSL REQUIRED)

# cpp-httplib ships only a pkg-config file on Debian 12.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# libsvm ships neither a CMake config nor a pkg-config file.
find_path(LIBSVM_INCLUDE_DIR svm.h PATH_SUFFIXES libsvm REQUIRED)
find_library(LIBSVM_LIBRARY svm REQUIRED)
add_library(libsvm::libsvm UNKNOWN IMPORTED)
set_target_properties(libsvm::libsvm PROPERTIES IMPORTED_LOCATION ${LIBSVM_LIBRARY}
                                                INTERFACE_INCLUDE_DIRECTORIES ${LIBSVM_INCLUDE_DIR})

# octomap's config exports variables, not targets.
add_library(octomap::octomap INTERFACE IMPORTED)
set_target_properties(octomap::octomap PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${OCTOMAP_INCLUDE_DIRS}"
                                                  INTERFACE_LINK_LIBRARIES "${OCTOMAP_LIBRARIES}")

if(CLEANMAP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(yaml-cpp REQUIRED)  # the route test reads api/openapi.yaml with a real parser
endif()
if(CLEANMAP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
