# pgdvio_ros_common: what the ROS recording readers share and that needs no ROS headers (image
# message decoding, CameraInfo, depth registration, the pairing/merging stream). Its headers stay
# valid C++17, since the ROS1 bag source (C++17) includes them.
add_library(pgdvio_ros_common STATIC
  ros_image.cpp
  camera_info.cpp
  depth_registration.cpp
  rgbd_imu_stream.cpp
)
set_target_properties(pgdvio_ros_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(pgdvio_ros_common
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(pgdvio_ros_common
  PUBLIC pgdvio::core opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs pgdvio::warnings)
add_library(pgdvio::ros_common ALIAS pgdvio_ros_common)
