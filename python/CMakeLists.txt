# The Python module `pgdvio` (pybind11 from Debian): Odometry fed with numpy arrays, datasets and
# simulated sequences as event iterators, trajectory evaluation as `pgdvio eval` does it.
# Built against Debian's Python (the top CMakeLists.txt sets Python3_EXECUTABLE to it).
set(PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE FILEPATH "Python for the pgdvio module")
find_package(pybind11 2.10 CONFIG REQUIRED)
pybind11_add_module(pgdvio_python MODULE NO_EXTRAS
  module.cpp
  arrays.cpp
  bind_odometry.cpp
  bind_sources.cpp
  bind_eval.cpp
)
set_target_properties(pgdvio_python PROPERTIES OUTPUT_NAME pgdvio)
target_compile_definitions(pgdvio_python PRIVATE PGDVIO_VERSION="${PROJECT_VERSION}")
target_link_libraries(pgdvio_python PRIVATE pgdvio::api pgdvio::warnings)
# The module is self-contained (the project's libraries are linked in statically): it goes where
# Debian's python3 looks, lib/python3/dist-packages under the prefix.
set(PGDVIO_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE PATH "where the Python module is installed")
install(TARGETS pgdvio_python LIBRARY DESTINATION ${PGDVIO_PYTHON_INSTALL_DIR})
