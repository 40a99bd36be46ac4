# A program built against the installed pgdvio package (docs/api.md):
#   cmake -S examples -B build-example -DCMAKE_PREFIX_PATH=<pgdvio's install prefix>
#   cmake --build build-example && build-example/pgdvio_example <prefix>/share/pgdvio/scenes/office.yaml 5
cmake_minimum_required(VERSION 3.22)
project(pgdvio_example LANGUAGES CXX)

find_package(pgdvio 0.1 REQUIRED)

add_executable(pgdvio_example odometry_example.cpp)
target_link_libraries(pgdvio_example PRIVATE pgdvio::pgdvio)
target_compile_options(pgdvio_example PRIVATE -Wall -Wextra)
