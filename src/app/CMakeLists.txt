add_executable(pgdvio
  main.cpp
  cmd_version.cpp
)
target_compile_definitions(pgdvio PRIVATE PGDVIO_VERSION="${PROJECT_VERSION}")
target_link_libraries(pgdvio PRIVATE pgdvio::core CLI11::CLI11 pgdvio::warnings)
