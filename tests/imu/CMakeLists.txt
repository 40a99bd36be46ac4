pgdvio_add_test(test_imu SOURCES test_propagator.cpp test_euroc_propagation.cpp test_static_initializer.cpp LIBS pgdvio::imu)
