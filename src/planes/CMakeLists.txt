# pgdvio_planes: plane landmarks (Sec. III-C, III-E): AHC extraction from depth, the closest-point
# measurement and its Jacobians.
add_library(pgdvio_planes
  plane_measurement.cpp
  plane_fit.cpp
  plane_extractor.cpp
)
target_include_directories(pgdvio_planes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pgdvio_planes
  PUBLIC pgdvio::core opencv_core
  PRIVATE opencv_imgproc pgdvio::warnings)
add_library(pgdvio::planes ALIAS pgdvio_planes)
# The per-pixel loops: sqrt and friends need not set errno (IEEE results unchanged).
set_source_files_properties(plane_extractor.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
