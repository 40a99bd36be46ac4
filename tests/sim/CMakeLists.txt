pgdvio_add_test(test_sim
  SOURCES test_scene_parse.cpp test_imu_consistency.cpp test_features.cpp
  LIBS pgdvio::sim)
