pgdvio_add_test(test_sim
  SOURCES test_scene_parse.cpp test_imu_consistency.cpp test_features.cpp test_render.cpp
          test_cid_sims_roundtrip.cpp test_builtin_scenes.cpp test_simulate_imu.cpp test_docs.cpp test_depth_model.cpp test_sensor_effects.cpp test_faults_sim.cpp test_texture_motion.cpp
  LIBS pgdvio::sim pgdvio::io opencv_imgcodecs opencv_imgproc opencv_video opencv_calib3d nlohmann_json::nlohmann_json)
