pgdvio_add_test(test_eval
  SOURCES test_trajectory_io.cpp test_association.cpp test_alignment.cpp test_expected_ate.cpp test_cli_eval.cpp
  LIBS pgdvio::eval pgdvio::io nlohmann_json::nlohmann_json opencv_imgcodecs)
