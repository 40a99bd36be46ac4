# Bag source tests: the tests write their own bags with rosbag's writer, so the pieces that touch
# ROS messages build as C++17 (like pgdvio_rosbag); the C++20 test uses only pgdvio's interface.
find_package(rosbag_storage REQUIRED)
find_package(sensor_msgs REQUIRED)
set(PGDVIO_ROS_LIBS ${rosbag_storage_LIBRARIES} rostime roscpp_serialization cpp_common)

add_library(pgdvio_synthetic_bag STATIC synthetic_bag.cpp)
set_target_properties(pgdvio_synthetic_bag PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(pgdvio_synthetic_bag
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${rosbag_storage_INCLUDE_DIRS} ${sensor_msgs_INCLUDE_DIRS})
target_link_libraries(pgdvio_synthetic_bag
  PUBLIC pgdvio::core
  PRIVATE ${PGDVIO_ROS_LIBS} opencv_imgproc opencv_imgcodecs pgdvio::warnings)

pgdvio_add_test(test_bag_source SOURCES test_bag_source.cpp
  LIBS pgdvio::rosbag pgdvio_synthetic_bag ${PGDVIO_ROS_LIBS} opencv_imgproc opencv_imgcodecs)
set_target_properties(test_bag_source PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(test_bag_source PRIVATE
  ${rosbag_storage_INCLUDE_DIRS} ${sensor_msgs_INCLUDE_DIRS})

pgdvio_add_test(test_bag_source_cxx20 SOURCES test_bag_source_cxx20.cpp
  LIBS pgdvio::rosbag pgdvio_synthetic_bag)

# Tools to show that memory does not grow with the bag's length (see write_synthetic_bag_main.cpp).
add_executable(pgdvio_write_synthetic_bag write_synthetic_bag_main.cpp)
target_link_libraries(pgdvio_write_synthetic_bag PRIVATE pgdvio_synthetic_bag pgdvio::warnings)
add_executable(pgdvio_read_bag read_bag_main.cpp)
target_link_libraries(pgdvio_read_bag PRIVATE pgdvio::rosbag pgdvio::warnings)

pgdvio_add_test(test_vcu_rvi_preset SOURCES test_vcu_rvi_preset.cpp
  LIBS pgdvio::io pgdvio_synthetic_bag)

# RealSense SDK recordings: the writer touches ROS messages (C++17); the tests use pgdvio's API.
add_library(pgdvio_realsense_bag_writer STATIC realsense_bag_writer.cpp)
set_target_properties(pgdvio_realsense_bag_writer PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(pgdvio_realsense_bag_writer
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${rosbag_storage_INCLUDE_DIRS} ${sensor_msgs_INCLUDE_DIRS})
target_link_libraries(pgdvio_realsense_bag_writer
  PUBLIC pgdvio::core pgdvio_synthetic_bag
  PRIVATE ${PGDVIO_ROS_LIBS} pgdvio::warnings)
pgdvio_add_test(test_realsense_bag SOURCES test_realsense_bag.cpp test_depth_registration.cpp
  LIBS pgdvio::io pgdvio::rosbag pgdvio::ros_common pgdvio_realsense_bag_writer opencv_core)
target_include_directories(test_realsense_bag PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_dependencies(test_realsense_bag pgdvio)
