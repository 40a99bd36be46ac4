# pgdvio_planes: plane landmarks (Sec. III-E): the closest-point measurement and its Jacobians.
add_library(pgdvio_planes
  plane_measurement.cpp
)
target_include_directories(pgdvio_planes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pgdvio_planes
  PUBLIC pgdvio::core
  PRIVATE pgdvio::warnings)
add_library(pgdvio::planes ALIAS pgdvio_planes)
