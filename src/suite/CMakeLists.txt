# pgdvio_suite: the benchmark suite behind `pgdvio bench`: suite files, the plan, sequence cache,
# run tasks (child processes of pgdvio), local and Slurm execution, results, tables and the plot.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
add_library(pgdvio_suite
  suite.cpp
  content_hash.cpp
  option_grid.cpp
  plan.cpp
  child_process.cpp
  sequence_cache.cpp
  run_verdict.cpp
  run_task.cpp
  progress_bar.cpp
  local_runner.cpp
  results.cpp
  tables.cpp
  ate_plot.cpp
  bench_outputs.cpp
  slurm_script.cpp
)
target_include_directories(pgdvio_suite PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pgdvio_suite
  PUBLIC pgdvio::core yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE pgdvio::io pgdvio::eval pgdvio::estimator fmt::fmt PkgConfig::PLPLOT Threads::Threads pgdvio::warnings)
add_library(pgdvio::suite ALIAS pgdvio_suite)
