# Recordings as robots and lidar vendors make them: ROS 1 bags and raw VLP-16 captures, each read
# into a missionlog::Recording that replay puts through the one pipeline. Below pipeline/, beside
# missionlog/ and sim/.

# Debian's ROS 1 libraries (librosbag-storage-dev, libroscpp-core-dev, libtf2-dev,
# libcv-bridge-dev and the message headers) ship catkin package files that expect a catkin
# workspace, so the libraries and include folders are named here.
set(cleanmap_ros_libraries rosbag_storage roslz4 roscpp_serialization rostime cpp_common
    console_bridge tf2 cv_bridge class_loader ament_index_cpp rcutils boost_filesystem)
set(cleanmap_ros_links)
foreach(lib IN LISTS cleanmap_ros_libraries)
  find_library(CLEANMAP_ROS_${lib} ${lib} REQUIRED)
  list(APPEND cleanmap_ros_links ${CLEANMAP_ROS_${lib}})
endforeach()
set(cleanmap_ros_includes /usr/include/pluginlib /usr/include/class_loader /usr/include/rcutils
    /usr/include/rcpputils /usr/include/ament_index_cpp)
find_library(CLEANMAP_PCAP pcap REQUIRED)

# The files that include ROS 1 message headers, as C++17: those headers rebind std::allocator<void>,
# which C++20's standard library no longer has. Their headers (ros_*.h) build in both.
add_library(cleanmap_recordings_ros STATIC ros_bag_file.cc ros_bag_writer.cc)
set_target_properties(cleanmap_recordings_ros PROPERTIES CXX_STANDARD 17)
target_include_directories(cleanmap_recordings_ros PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(cleanmap_recordings_ros SYSTEM PRIVATE ${cleanmap_ros_includes}
                           ${OpenCV_INCLUDE_DIRS})
target_link_libraries(cleanmap_recordings_ros
  PUBLIC Eigen3::Eigen cleanmap_perception_floor
  PRIVATE ${cleanmap_ros_links} opencv_core cleanmap_warnings)

add_library(cleanmap_recordings STATIC bag_recording.cc bag_topics.cc mission_bag.cc
  pcap_capture.cc pcap_recording.cc velodyne_decoder.cc)
target_include_directories(cleanmap_recordings PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cleanmap_recordings
  PUBLIC cleanmap_missionlog cleanmap_geometry cleanmap_perception_floor cleanmap_perception_laser
         cleanmap_perception_lidar
  PRIVATE cleanmap_recordings_ros nlohmann_json::nlohmann_json yaml-cpp ${CLEANMAP_PCAP}
          cleanmap_common cleanmap_warnings)

if(CLEANMAP_BUILD_TESTS)
  cleanmap_test(recordings_test
    SOURCES velodyne_decoder_test.cc bag_recording_test.cc pcap_recording_test.cc
    LIBS cleanmap_recordings cleanmap_recordings_ros)
endif()
