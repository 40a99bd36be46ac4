# pgdvio_planes: plane landmarks (Sec. III-C, III-E): AHC extraction from depth, the closest-point
# measurement and its Jacobians, the plane landmarks' updates in the state.
add_library(pgdvio_planes
  plane_measurement.cpp
  plane_fit.cpp
  plane_extractor.cpp
  plane_extractor_blocks.cpp
  plane_extractor_refine.cpp
  plane_updater.cpp
)
target_include_directories(pgdvio_planes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pgdvio_planes
  PUBLIC pgdvio::core pgdvio::state opencv_core
  PRIVATE opencv_imgproc pgdvio::warnings)
add_library(pgdvio::planes ALIAS pgdvio_planes)
# The per-pixel loops are written to vectorize (baseline x86-64, no -march): sqrt need not set
# errno; -fno-trapping-math lets GCC if-convert the float compares; -fassociative-math (with
# -fno-signed-zeros) lets it split the float sums of a block into SIMD lanes (the order of
# additions changes, deterministically for a given build).
set_source_files_properties(plane_extractor.cpp plane_extractor_blocks.cpp plane_extractor_refine.cpp PROPERTIES COMPILE_OPTIONS
  "-fno-math-errno;-fno-trapping-math;-fassociative-math;-fno-signed-zeros")
# The block sweep's AVX2 copy passes 8-float vectors between its own inlined helpers (internal
# linkage): the ABI note GCC gives for that concerns calls between objects, of which there are none.
set_property(SOURCE plane_extractor_blocks.cpp APPEND PROPERTY COMPILE_OPTIONS "-Wno-psabi")
