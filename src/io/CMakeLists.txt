# pgdvio_io: sources are added here as the stage is built.
add_subdirectory(rosbag)
