pgdvio_add_test(test_io
  SOURCES test_options_yaml.cpp test_config.cpp test_calibration.cpp test_cid_sims_source.cpp test_tum_source.cpp
  LIBS pgdvio::io)
add_subdirectory(rosbag)
