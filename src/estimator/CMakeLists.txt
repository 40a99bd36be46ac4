add_library(pgdvio_estimator
  estimator.cpp
  frame_preparer.cpp
  dynamic_initializer.cpp
  timing_stats.cpp
  drift_stage.cpp
  health_monitor.cpp
  options_check.cpp
)
target_include_directories(pgdvio_estimator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pgdvio_estimator
  PUBLIC pgdvio::core pgdvio::imu pgdvio::state pgdvio::points pgdvio::planes pgdvio::drift
  PRIVATE pgdvio::warnings)
add_library(pgdvio::estimator ALIAS pgdvio_estimator)
