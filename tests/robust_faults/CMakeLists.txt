# Faults the estimator survives (docs/robustness.md), on simulated data.
pgdvio_add_test(test_faults SOURCES test_faults.cpp LIBS pgdvio::estimator pgdvio::sim pgdvio::eval)
pgdvio_add_test(test_plain_wall_filter SOURCES test_plain_wall_filter.cpp LIBS pgdvio::estimator pgdvio::sim pgdvio::eval)
pgdvio_add_test(test_plain_wall_tracks SOURCES test_plain_wall_tracks.cpp LIBS pgdvio::estimator pgdvio::sim)
pgdvio_add_test(test_health_monitor SOURCES test_health_monitor.cpp LIBS pgdvio::estimator)
# The plain wall's measurements (docs/robustness.md): a tool, not a test.
add_executable(plain_wall_diag plain_wall_diag.cpp)
target_link_libraries(plain_wall_diag PRIVATE pgdvio::estimator pgdvio::sim pgdvio::eval)
target_include_directories(plain_wall_diag PRIVATE ${PROJECT_SOURCE_DIR}/tests)
