pgdvio_add_test(test_filter_consistency SOURCES test_nees.cpp LIBS pgdvio::state pgdvio::imu pgdvio::points)
