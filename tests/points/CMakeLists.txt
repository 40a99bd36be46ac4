pgdvio_add_test(test_points
  SOURCES test_depth_lookup.cpp test_point_tracker.cpp test_reference_patch.cpp test_triangulation.cpp
          test_point_projection.cpp test_point_updater.cpp test_noise_estimator.cpp
  LIBS pgdvio::points pgdvio::state opencv_imgcodecs opencv_imgproc opencv_features2d)
pgdvio_add_test(test_points_sim
  SOURCES test_point_updater_sim.cpp
  LIBS pgdvio::points pgdvio::sim)
