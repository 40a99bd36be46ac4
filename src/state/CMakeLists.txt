add_library(pgdvio_state
  state.cpp
)
target_include_directories(pgdvio_state PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pgdvio_state PUBLIC pgdvio::core pgdvio::imu PRIVATE pgdvio::warnings)
add_library(pgdvio::state ALIAS pgdvio_state)
