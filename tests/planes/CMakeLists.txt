pgdvio_add_test(test_plane_measurement SOURCES test_plane_measurement.cpp LIBS pgdvio::planes)
pgdvio_add_test(test_planes
  SOURCES test_plane_fit.cpp test_plane_extractor_sim.cpp test_plane_extractor_tum.cpp
  LIBS pgdvio::planes pgdvio::sim opencv_imgproc opencv_imgcodecs)
pgdvio_add_test(test_plane_grazing SOURCES test_plane_grazing.cpp LIBS pgdvio::planes pgdvio::sim)
pgdvio_add_test(test_plane_updater SOURCES test_plane_updater.cpp test_plane_association.cpp LIBS pgdvio::planes pgdvio::sim)
