add_executable(pgdvio
  main.cpp
  cmd_version.cpp
  cmd_eval.cpp
  cmd_eval_map.cpp
  cmd_info.cpp
  cmd_simulate.cpp
  cmd_run.cpp
  run_input.cpp
  run_profile.cpp
  options_check.cpp
  cmd_simulate_imu.cpp
  cmd_config.cpp
  cmd_report.cpp
  cmd_bench.cpp
)
target_compile_definitions(pgdvio PRIVATE PGDVIO_VERSION="${PROJECT_VERSION}")
target_link_libraries(pgdvio PRIVATE pgdvio::core pgdvio::io pgdvio::eval pgdvio::sim pgdvio::estimator pgdvio::report pgdvio::api pgdvio::suite CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json pgdvio::warnings)
