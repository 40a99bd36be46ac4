# ROS 2 bag tests: the tests write their own bags (CDR, sqlite3, MCAP) from the format documents.
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PGDVIO_TEST_ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(PGDVIO_TEST_LZ4 REQUIRED IMPORTED_TARGET liblz4)

add_library(pgdvio_ros2_bag_writer STATIC ros2_bag_writer.cpp)
target_include_directories(pgdvio_ros2_bag_writer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pgdvio_ros2_bag_writer
  PUBLIC pgdvio::core pgdvio_synthetic_bag opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs SQLite::SQLite3 PkgConfig::PGDVIO_TEST_ZSTD
          PkgConfig::PGDVIO_TEST_LZ4 pgdvio::warnings)

pgdvio_add_test(test_ros2_source SOURCES test_ros2_source.cpp
  LIBS pgdvio::io pgdvio::ros2 pgdvio_ros2_bag_writer)
add_dependencies(test_ros2_source pgdvio)
target_include_directories(test_ros2_source PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)

# `pgdvio run` on ROS 2 bags converted from a simulated sequence gives the folder's trajectory.
pgdvio_add_test(test_cli_ros2_run SOURCES test_cli_ros2_run.cpp
  LIBS pgdvio::io pgdvio_ros2_bag_writer nlohmann_json::nlohmann_json)
target_include_directories(test_cli_ros2_run PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_dependencies(test_cli_ros2_run pgdvio)

# Not a test: writes a long ROS 2 bag to measure peak memory of reading it.
add_executable(pgdvio_write_ros2_bag write_ros2_bag_main.cpp)
target_link_libraries(pgdvio_write_ros2_bag PRIVATE pgdvio_ros2_bag_writer pgdvio::warnings)
