# Google Benchmark micro-benchmarks and the end-to-end suite; each stage adds its own.

# Point front end (src/points), on the real fr1/desk frames when present.
if(NOT DEFINED PGDVIO_SHARED_DATA)
  set(PGDVIO_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data")
endif()
add_executable(bench_points points_tracker.cpp points_update.cpp)
target_link_libraries(bench_points PRIVATE pgdvio::points opencv_imgcodecs opencv_imgproc opencv_video opencv_features2d benchmark::benchmark benchmark::benchmark_main pgdvio::warnings)
target_compile_definitions(bench_points PRIVATE PGDVIO_SHARED_DATA="${PGDVIO_SHARED_DATA}")

# Simulator rendering speed (src/sim).
add_executable(bench_sim sim_render.cpp)
target_link_libraries(bench_sim PRIVATE pgdvio::sim opencv_imgcodecs benchmark::benchmark benchmark::benchmark_main pgdvio::warnings)
target_compile_definitions(bench_sim PRIVATE PGDVIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Estimator per-frame cost and the filter core (src/estimator, src/state, src/imu).
add_executable(bench_estimator estimator_frame.cpp)
target_link_libraries(bench_estimator PRIVATE pgdvio::estimator pgdvio::sim benchmark::benchmark benchmark::benchmark_main pgdvio::warnings)
target_compile_definitions(bench_estimator PRIVATE PGDVIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Plane extraction (src/planes), on the real fr3/cabinet key frames when present.
add_executable(bench_planes planes_extract.cpp)
target_link_libraries(bench_planes PRIVATE pgdvio::planes opencv_imgcodecs benchmark::benchmark benchmark::benchmark_main pgdvio::warnings)
target_compile_definitions(bench_planes PRIVATE PGDVIO_SHARED_DATA="${PGDVIO_SHARED_DATA}")

# Graph-based drift detection (src/drift): 30 local planes against 100, FGM included.
add_executable(bench_drift drift_detect.cpp)
target_link_libraries(bench_drift PRIVATE pgdvio::drift benchmark::benchmark benchmark::benchmark_main pgdvio::warnings)
target_include_directories(bench_drift PRIVATE ${PROJECT_SOURCE_DIR}/tests/drift)  # plane_scenes.hpp

# Long run (src/estimator over src/sim): peak memory and per-frame time per simulated minute.
add_executable(bench_long_run long_run.cpp)
target_link_libraries(bench_long_run PRIVATE pgdvio::estimator pgdvio::sim pgdvio::warnings)
target_compile_definitions(bench_long_run PRIVATE PGDVIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# PNG decoding and encoding per frame (src/io/png against OpenCV), TUM fr1/rpy and simulator frames.
add_executable(bench_io io_png.cpp)
target_link_libraries(bench_io PRIVATE pgdvio::png pgdvio::sim opencv_imgcodecs benchmark::benchmark benchmark::benchmark_main pgdvio::warnings)
target_compile_definitions(bench_io PRIVATE PGDVIO_SHARED_DATA="${PGDVIO_SHARED_DATA}" PGDVIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Monte-Carlo NEES on rendered images (src/estimator over src/sim): the filter's consistency with
# the whole front end (README, "The filter core").
add_executable(bench_nees_rendered nees_rendered.cpp)
target_link_libraries(bench_nees_rendered PRIVATE pgdvio::estimator pgdvio::sim pgdvio::io opencv_core pgdvio::warnings)
target_include_directories(bench_nees_rendered PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # sim_truth.hpp, test_scenes.hpp
