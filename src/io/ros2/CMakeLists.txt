# pgdvio_ros2: ROS 2 bags (rosbag2 sqlite3 and MCAP storage, CDR messages) without ROS.
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PGDVIO_ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(PGDVIO_LZ4 REQUIRED IMPORTED_TARGET liblz4)

add_library(pgdvio_ros2 STATIC
  cdr.cpp
  sqlite_storage.cpp
  mcap_storage.cpp
  ros2_source.cpp
)
set_target_properties(pgdvio_ros2 PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(pgdvio_ros2
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pgdvio_ros2
  PUBLIC pgdvio::core
  PRIVATE pgdvio::ros_common yaml-cpp SQLite::SQLite3 PkgConfig::PGDVIO_ZSTD PkgConfig::PGDVIO_LZ4
          pgdvio::warnings)
add_library(pgdvio::ros2 ALIAS pgdvio_ros2)
