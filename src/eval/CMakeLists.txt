# pgdvio_eval: association, alignment, trajectory error metrics and their plots.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
add_library(pgdvio_eval
  association.cpp
  alignment.cpp
  error_stats.cpp
  trajectory_eval.cpp
  trajectory_plot.cpp
)
target_include_directories(pgdvio_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pgdvio_eval PUBLIC pgdvio::core pgdvio::io PRIVATE fmt::fmt PkgConfig::PLPLOT pgdvio::warnings)
add_library(pgdvio::eval ALIAS pgdvio_eval)
