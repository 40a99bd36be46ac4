# pgdvio_api: the public interface of the library: the I/O-free streaming Odometry
# (pgdvio/odometry.hpp) and, beside it, recordings on disk, simulated sequences and trajectory
# evaluation, and the run's summary.json (pgdvio/run_summary.hpp). Installed as part of libpgdvio (cmake/pgdvioPackage.cmake).
add_library(pgdvio_api
  odometry.cpp
  recording.cpp
  simulation.cpp
  evaluation.cpp
  run_summary.cpp
)
target_include_directories(pgdvio_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pgdvio_api
  PUBLIC pgdvio::core pgdvio::estimator pgdvio::io pgdvio::sim pgdvio::eval nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp pgdvio::warnings)
add_library(pgdvio::api ALIAS pgdvio_api)
