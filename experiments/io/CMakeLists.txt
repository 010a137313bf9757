omnilrf_add_library(io
  PUBLIC_DEPS omnilrf::core omnilrf::sensors nlohmann_json::nlohmann_json
  PRIVATE_DEPS ZLIB::ZLIB)

# ROS1 bags through Debian's rosbag_storage (librosbag-storage-dev, libroscpp-core-dev and the
# message packages). Its message headers do not compile as C++20, so the one file that includes
# them is an object library built as C++17 (see ros_bag_messages.h). Optional: without it a .bag
# input fails with a message saying how to get the support.
find_path(OMNILRF_ROSBAG_INCLUDE_DIR rosbag/bag.h)
find_path(OMNILRF_PLUGINLIB_INCLUDE_DIR pluginlib/class_loader.hpp PATH_SUFFIXES pluginlib)
find_path(OMNILRF_LASERSCAN_INCLUDE_DIR sensor_msgs/LaserScan.h)
find_path(OMNILRF_TF2_MSGS_INCLUDE_DIR tf2_msgs/TFMessage.h)
find_path(OMNILRF_NAV_MSGS_INCLUDE_DIR nav_msgs/Odometry.h)
set(omnilrf_ros_libraries)
foreach(lib rosbag_storage roscpp_serialization rostime cpp_common console_bridge roslz4 bz2)
  find_library(OMNILRF_ROS_${lib} ${lib})
  list(APPEND omnilrf_ros_libraries ${OMNILRF_ROS_${lib}})
endforeach()
if(OMNILRF_ROSBAG_INCLUDE_DIR AND OMNILRF_PLUGINLIB_INCLUDE_DIR AND OMNILRF_LASERSCAN_INCLUDE_DIR
   AND OMNILRF_TF2_MSGS_INCLUDE_DIR AND OMNILRF_NAV_MSGS_INCLUDE_DIR AND OMNILRF_ROS_rosbag_storage
   AND OMNILRF_ROS_roscpp_serialization AND OMNILRF_ROS_rostime AND OMNILRF_ROS_cpp_common
   AND OMNILRF_ROS_console_bridge AND OMNILRF_ROS_roslz4 AND OMNILRF_ROS_bz2)
  set(OMNILRF_HAVE_ROSBAG ON CACHE INTERNAL "")
  add_library(omnilrf_io_rosbag OBJECT rosbag/ros_bag_messages.cc rosbag/ros_bag_records.cc)
  set_target_properties(omnilrf_io_rosbag PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  target_include_directories(omnilrf_io_rosbag PRIVATE ${PROJECT_SOURCE_DIR})
  # The ROS2 pluginlib, class_loader, rcutils, rcpputils and ament_index_cpp of Debian 12 keep
  # their headers one folder deeper than rosbag_storage's includes expect.
  get_filename_component(omnilrf_ros_include_root ${OMNILRF_PLUGINLIB_INCLUDE_DIR} DIRECTORY)
  target_include_directories(omnilrf_io_rosbag SYSTEM PRIVATE
      ${OMNILRF_ROSBAG_INCLUDE_DIR} ${OMNILRF_PLUGINLIB_INCLUDE_DIR}
      ${omnilrf_ros_include_root}/class_loader ${omnilrf_ros_include_root}/rcutils
      ${omnilrf_ros_include_root}/rcpputils ${omnilrf_ros_include_root}/ament_index_cpp)
  omnilrf_target_warnings(omnilrf_io_rosbag)
  target_sources(omnilrf_io PRIVATE $<TARGET_OBJECTS:omnilrf_io_rosbag>)
  target_link_libraries(omnilrf_io PRIVATE ${omnilrf_ros_libraries})
  message(STATUS "omnilrf: ROS1 bag support through rosbag_storage")
else()
  set(OMNILRF_HAVE_ROSBAG OFF CACHE INTERNAL "")
  target_sources(omnilrf_io PRIVATE rosbag/ros_bag_messages_unavailable.cc)
  message(STATUS "omnilrf: rosbag_storage not found; .bag inputs are refused "
                 "(scripts/install-deps.sh installs it)")
endif()
