// The `pgdvio` Python module (docs/api.md, "Python"). Bad files and bad options raise
// pgdvio.InputError (a ValueError), with the file and line where there is one.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "pgdvio/core/error.hpp"

PYBIND11_MODULE(pgdvio, m) {
  namespace py = pybind11;
  m.doc() = "pgdvio: RGB-D + IMU odometry with plane landmarks (PGD-VIO)";
  m.attr("__version__") = PGDVIO_VERSION;
  py::register_exception<pgdvio::InputError>(m, "InputError", PyExc_ValueError);
  pgdvio::python::bind_odometry(m);
  pgdvio::python::bind_sources(m);
  pgdvio::python::bind_eval(m);
}
