pgdvio_add_test(test_imu SOURCES test_propagator.cpp test_euroc_propagation.cpp LIBS pgdvio::imu)
