pgdvio_add_test(test_points
  SOURCES test_depth_lookup.cpp test_point_tracker.cpp
  LIBS pgdvio::points opencv_imgcodecs opencv_imgproc)
