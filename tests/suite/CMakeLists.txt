# The suite library on hand-made suites and results: parsing and its errors, the option grid
# and the configurations it writes, the paper's failure rule, the tables and the plot.
pgdvio_add_test(test_suite SOURCES test_suite_file.cpp test_option_grid.cpp test_run_verdict.cpp test_tables.cpp
  LIBS pgdvio::suite pgdvio::io pgdvio::estimator yaml-cpp nlohmann_json::nlohmann_json)
# The built `pgdvio bench` on bench/suites/smoke.yaml end to end: the table against the per-run
# results (recomputed with `pgdvio eval`), the forced failure as "/", resume and --collect.
pgdvio_add_test(test_suite_bench_cli SOURCES test_bench_cli.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_suite_bench_cli pgdvio)
# The smoke suite through a single-node Slurm started from Debian's packages in a temporary
# folder; skips with a message where the daemons cannot start.
pgdvio_add_test(test_suite_slurm SOURCES test_bench_slurm.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_suite_slurm pgdvio)
