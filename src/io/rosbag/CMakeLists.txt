# pgdvio_rosbag: the ROS1 bag source. ROS message headers are not valid C++20, so this library
# builds as C++17 and its public headers carry no ROS types.
find_package(rosbag_storage REQUIRED)
find_package(sensor_msgs REQUIRED)

add_library(pgdvio_rosbag
  bag_source.cpp
  bag_structure.cpp
  realsense_bag.cpp
)
set_target_properties(pgdvio_rosbag PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(pgdvio_rosbag
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/../include
  PRIVATE ${rosbag_storage_INCLUDE_DIRS} ${sensor_msgs_INCLUDE_DIRS})
target_link_libraries(pgdvio_rosbag
  PUBLIC pgdvio::core pgdvio::ros_common
  PRIVATE ${rosbag_storage_LIBRARIES} rostime roscpp_serialization cpp_common console_bridge
          opencv_imgproc opencv_imgcodecs pgdvio::warnings)
add_library(pgdvio::rosbag ALIAS pgdvio_rosbag)

