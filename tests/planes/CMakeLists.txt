pgdvio_add_test(test_plane_measurement SOURCES test_plane_measurement.cpp LIBS pgdvio::planes)
