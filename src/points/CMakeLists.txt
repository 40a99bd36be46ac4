# pgdvio_points: front end (FAST + KLT), depth-fused triangulation, MSCKF and SLAM point updates.
add_library(pgdvio_points
  depth_lookup.cpp
  point_tracker.cpp
  reference_patch.cpp
  feature_database.cpp
  triangulation.cpp
  point_projection.cpp
  noise_estimator.cpp
  point_updater.cpp
)
target_include_directories(pgdvio_points PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pgdvio_points
  PUBLIC pgdvio::core pgdvio::state opencv_core
  PRIVATE opencv_imgproc opencv_video opencv_features2d opencv_calib3d pgdvio::warnings)
add_library(pgdvio::points ALIAS pgdvio_points)
