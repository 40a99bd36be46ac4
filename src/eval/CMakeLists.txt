# pgdvio_eval: association, alignment, trajectory error metrics and their plots, plane-map metrics.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
# Boost.Geometry (header-only) for the polygon unions and intersections of the plane-map metrics.
find_package(Boost 1.74 REQUIRED)
add_library(pgdvio_eval
  association.cpp
  alignment.cpp
  error_stats.cpp
  trajectory_eval.cpp
  trajectory_plot.cpp
  plot_device.cpp
  plane_map_eval.cpp
)
target_include_directories(pgdvio_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pgdvio_eval PUBLIC pgdvio::core pgdvio::io PRIVATE fmt::fmt PkgConfig::PLPLOT Boost::headers nlohmann_json::nlohmann_json pgdvio::warnings)
add_library(pgdvio::eval ALIAS pgdvio_eval)
