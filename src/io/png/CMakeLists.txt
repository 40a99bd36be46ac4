# pgdvio_png: a PNG decoder and encoder for the formats the datasets use (8-bit grey and RGB,
# 16-bit grey depth) on libdeflate, for the folder readers and the simulator's writer.
find_path(LIBDEFLATE_INCLUDE_DIR libdeflate.h REQUIRED)
find_library(LIBDEFLATE_LIBRARY deflate REQUIRED)
add_library(pgdvio_png STATIC
  png_decoder.cpp
  png_encoder.cpp
)
set_target_properties(pgdvio_png PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(pgdvio_png PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${LIBDEFLATE_INCLUDE_DIR})
target_link_libraries(pgdvio_png PUBLIC pgdvio::core opencv_core PRIVATE ${LIBDEFLATE_LIBRARY} pgdvio::warnings)
add_library(pgdvio::png ALIAS pgdvio_png)
