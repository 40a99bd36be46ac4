#pragma once
// The parts of the `pgdvio` module, each defined in its own file.
#include <pybind11/pybind11.h>

#include "pgdvio/estimator/estimator.hpp"

namespace pgdvio::python {

namespace py = pybind11;

void bind_odometry(py::module_& m);
void bind_sources(py::module_& m);
void bind_eval(py::module_& m);

/// The counters and health of a run, as dicts (the names of summary.json).
py::dict stats_dict(const EstimatorStats& s);
py::dict health_dict(const HealthStats& h, const EstimatorStats& s);
py::list plane_map_list(const std::vector<MapPlane>& planes);

}  // namespace pgdvio::python
