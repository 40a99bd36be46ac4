pgdvio_add_test(test_filter_consistency SOURCES test_nees.cpp LIBS pgdvio::state pgdvio::imu pgdvio::points)
pgdvio_add_test(test_estimator SOURCES test_dynamic_initializer.cpp test_estimator_sim.cpp LIBS pgdvio::estimator pgdvio::sim)
pgdvio_add_test(test_timing_stats SOURCES test_timing_stats.cpp LIBS pgdvio::estimator)
pgdvio_add_test(test_nees_pipeline SOURCES test_nees_pipeline.cpp LIBS pgdvio::estimator pgdvio::sim)
