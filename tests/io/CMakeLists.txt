pgdvio_add_test(test_io
  SOURCES test_options_yaml.cpp test_config.cpp test_calibration.cpp test_cid_sims_source.cpp test_tum_source.cpp
          test_prefetch_source.cpp
  LIBS pgdvio::io)
# The built `pgdvio info` command.
pgdvio_add_test(test_io_cli_info SOURCES test_cli_info.cpp LIBS opencv_core opencv_imgcodecs)
add_dependencies(test_io_cli_info pgdvio)
# The built `pgdvio simulate` + `pgdvio run` end to end.
pgdvio_add_test(test_io_cli_run SOURCES test_cli_run.cpp LIBS nlohmann_json::nlohmann_json Eigen3::Eigen)
add_dependencies(test_io_cli_run pgdvio)
# The same on the real TUM fr1/rpy fixture (skips without ../shared/data).
pgdvio_add_test(test_io_cli_real_fixture SOURCES test_cli_real_fixture.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_io_cli_real_fixture pgdvio)
# `pgdvio run` with the reader thread against --threads 1: byte-identical output (simulated and real).
pgdvio_add_test(test_io_cli_threads SOURCES test_cli_threads.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_io_cli_threads pgdvio)
# open_dataset on bags written by the bag tests' writer (tests/io/rosbag).
pgdvio_add_test(test_io_open_bag SOURCES test_open_dataset_bag.cpp
  LIBS pgdvio::io pgdvio_synthetic_bag)
add_subdirectory(rosbag)
add_subdirectory(ros2)

# Not a test: writes a long CID-SIMS folder to measure peak memory of reading it.
add_executable(make_long_cid_sims make_long_cid_sims.cpp)
target_link_libraries(make_long_cid_sims PRIVATE opencv_core opencv_imgcodecs pgdvio::warnings)
# pgdvio's PNG decoder and encoder against OpenCV/libpng (real fixtures when present).
find_package(PNG REQUIRED)
pgdvio_add_test(test_io_png SOURCES test_png.cpp LIBS pgdvio::png opencv_imgcodecs PNG::PNG)
