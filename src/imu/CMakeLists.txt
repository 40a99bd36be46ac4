add_library(pgdvio_imu
  imu_state.cpp
  propagator.cpp
  static_initializer.cpp
)
target_include_directories(pgdvio_imu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pgdvio_imu PUBLIC pgdvio::core PRIVATE pgdvio::warnings)
add_library(pgdvio::imu ALIAS pgdvio_imu)
