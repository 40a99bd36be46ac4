# Bad input and determinism through the built `pgdvio` (docs/robustness.md).
pgdvio_add_test(test_robust_files SOURCES test_bad_files.cpp LIBS opencv_core opencv_imgcodecs opencv_imgproc)
add_dependencies(test_robust_files pgdvio)
pgdvio_add_test(test_robust_warnings SOURCES test_warned_input.cpp LIBS nlohmann_json::nlohmann_json opencv_core)
add_dependencies(test_robust_warnings pgdvio)
pgdvio_add_test(test_robust_config SOURCES test_bad_config.cpp LIBS opencv_core)
add_dependencies(test_robust_config pgdvio)
pgdvio_add_test(test_robust_bag_scene SOURCES test_bad_bag_scene.cpp LIBS pgdvio_synthetic_bag)
add_dependencies(test_robust_bag_scene pgdvio)
pgdvio_add_test(test_robust_determinism SOURCES test_determinism.cpp LIBS nlohmann_json::nlohmann_json opencv_core)
add_dependencies(test_robust_determinism pgdvio)
# The checks behind the command line's messages, as a library (src/io input_checks).
pgdvio_add_test(test_robust_input_checks SOURCES test_input_checks.cpp LIBS pgdvio::io)
