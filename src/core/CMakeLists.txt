add_library(pgdvio_core
  so3.cpp
  camera.cpp
)
target_include_directories(pgdvio_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pgdvio_core PUBLIC Eigen3::Eigen opencv_core PRIVATE pgdvio::warnings)
add_library(pgdvio::core ALIAS pgdvio_core)
