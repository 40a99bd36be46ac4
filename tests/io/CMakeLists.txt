pgdvio_add_test(test_io
  SOURCES test_options_yaml.cpp test_config.cpp test_calibration.cpp
  LIBS pgdvio::io)
add_subdirectory(rosbag)
