# pgdvio_io: dataset readers, calibration and configuration files.
add_subdirectory(png)
add_subdirectory(ros_common)
add_subdirectory(rosbag)
add_subdirectory(ros2)

add_library(pgdvio_io
  options_yaml.cpp
  calibration.cpp
  config.cpp
  text_table.cpp
  folder_source.cpp
  frame_lists.cpp
  dataset.cpp
  input_checks.cpp
  trajectory.cpp
  plane_map_io.cpp
  source_profile.cpp
  prefetch_source.cpp
)
target_include_directories(pgdvio_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pgdvio_io
  PUBLIC pgdvio::core yaml-cpp opencv_core Threads::Threads
  PRIVATE pgdvio::png pgdvio::rosbag pgdvio::ros2 pgdvio::ros_common opencv_imgproc opencv_imgcodecs fmt::fmt nlohmann_json::nlohmann_json pgdvio::warnings)
add_library(pgdvio::io ALIAS pgdvio_io)
