# libFuzzer targets (PGDVIO_FUZZ=ON, clang): one executable per parser. Run them with
# scripts/fuzz; seed corpora in corpus/<target>/ (docs/robustness.md records the runs).
function(pgdvio_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_link_libraries(${name} PRIVATE ${F_LIBS} pgdvio::warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

pgdvio_add_fuzzer(fuzz_scene SOURCES fuzz_scene.cpp LIBS pgdvio::sim)
pgdvio_add_fuzzer(fuzz_calibration SOURCES fuzz_calibration.cpp LIBS pgdvio::io)
pgdvio_add_fuzzer(fuzz_tum SOURCES fuzz_tum.cpp LIBS pgdvio::io opencv_imgcodecs)
pgdvio_add_fuzzer(fuzz_cid_sims SOURCES fuzz_cid_sims.cpp LIBS pgdvio::io opencv_imgcodecs)
pgdvio_add_fuzzer(fuzz_bag SOURCES fuzz_bag.cpp LIBS pgdvio::rosbag)
# The config target reads the estimator's options structs (headers, inline visit()) but runs none
# of the estimator: it takes the headers' folders and leaves the estimator's libraries unbuilt.
pgdvio_add_fuzzer(fuzz_config SOURCES fuzz_config.cpp ${PROJECT_SOURCE_DIR}/src/app/options_check.cpp
  LIBS pgdvio::io)
target_include_directories(fuzz_config PRIVATE ${PROJECT_SOURCE_DIR}/src/app)
foreach(lib imu state points planes drift estimator)
  target_include_directories(fuzz_config PRIVATE ${PROJECT_SOURCE_DIR}/src/${lib}/include)
endforeach()
