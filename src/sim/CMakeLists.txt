add_library(pgdvio_sim
  scene.cpp
  trajectory.cpp
  scene_trajectory.cpp
  geometry.cpp
  simulation.cpp
  features.cpp
  renderer.cpp
  capture.cpp
  sensor_presets.cpp
  source.cpp
  writer.cpp
  imu_synthesis.cpp
)
target_include_directories(pgdvio_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pgdvio_sim
  PUBLIC pgdvio::core opencv_core
  PRIVATE pgdvio::png yaml-cpp opencv_imgproc opencv_imgcodecs fmt::fmt nlohmann_json::nlohmann_json Threads::Threads pgdvio::warnings)
add_library(pgdvio::sim ALIAS pgdvio_sim)
# The renderer's per-pixel loops: sqrt and friends need not set errno (IEEE results unchanged).
target_compile_options(pgdvio_sim PRIVATE -fno-math-errno)
# The renderer's per-pixel loops are written to vectorize (baseline x86-64, no -march): -O3
# gives GCC's full vectorizer and emulated gathers for the noise tables; -fno-trapping-math lets
# it if-convert float compares and conversions (FP exception flags only; results unchanged).
set_source_files_properties(renderer.cpp PROPERTIES COMPILE_OPTIONS "-O3;-fno-trapping-math;-ffp-contract=off")
