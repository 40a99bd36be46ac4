// pgdvio.evaluate (files or arrays, the numbers of `pgdvio eval --json`), and trajectory files.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "pgdvio/core/error.hpp"
#include "pgdvio/evaluation.hpp"

namespace pgdvio::python {
namespace {

py::dict stats_of(const ErrorStats& s) {
  py::dict d;
  d["rmse"] = s.rmse, d["mean"] = s.mean, d["median"] = s.median, d["max"] = s.max;
  d["min"] = s.min, d["std"] = s.std, d["sse"] = s.sse, d["count"] = s.count;
  return d;
}

/// The keys and values of `pgdvio eval --json` (src/app/cmd_eval.cpp), file names aside.
py::dict result_dict(const TrajectoryEvalResult& r, const TrajectoryEvalOptions& o) {
  py::dict j = stats_of(r.translation);
  j.attr("pop")("count");
  j["pairs"] = r.pairs;
  j["evaluated"] = r.evaluated;
  j["aligned_on"] = r.aligned_on;
  j["align"] = o.align;
  j["segments"] = o.segments;
  j["max_dt"] = o.max_dt;
  j["scale"] = r.alignment.s;
  py::dict a;
  a["rotation"] = Eigen::Matrix3d(r.alignment.R);
  a["translation"] = Eigen::Vector3d(r.alignment.t);
  a["scale"] = r.alignment.s;
  j["alignment"] = a;
  j["rotation_deg"] = stats_of(r.rotation_deg);
  j["rotation_orientation_aligned_deg"] = stats_of(r.rotation_aligned_deg);
  j["standing_still"] = stats_of(r.standing_still);
  py::dict rpe;
  rpe["delta"] = o.rpe_delta;
  rpe["pairs"] = r.rpe_translation.count;
  rpe["translation"] = stats_of(r.rpe_translation);
  rpe["rotation_deg"] = stats_of(r.rpe_rotation_deg);
  j["rpe"] = rpe;
  return j;
}

}  // namespace

void bind_eval(py::module_& m) {
  m.def("evaluate",
        [](const py::object& gt, const py::object& est, const std::string& align, int align_first, bool segments,
           double segment_gap, double max_dt, int rpe_delta) {
          TrajectoryEvalOptions o;
          o.align = align, o.align_first = align_first, o.segments = segments;
          o.segment_gap = segment_gap, o.max_dt = max_dt, o.rpe_delta = rpe_delta;
          if (py::isinstance<py::str>(gt) != py::isinstance<py::str>(est))
            throw py::value_error("gt and est: both file names or both arrays");
          if (py::isinstance<py::str>(gt)) {
            TrajectoryReadReport report;
            py::dict d = result_dict(evaluate_trajectory_files(gt.cast<std::string>(), est.cast<std::string>(), o, &report), o);
            d["gt_duplicates_dropped"] = report.duplicates_dropped;
            return d;
          }
          using Rows = py::array_t<double, py::array::c_style | py::array::forcecast>;
          const TrajectoryEvalOutcome out = evaluate_trajectory(rows_trajectory(gt.cast<Rows>()), rows_trajectory(est.cast<Rows>()), o);
          if (!out.result) throw InputError("evaluate: " + out.failure);
          return result_dict(*out.result, o);
        },
        py::arg("gt"), py::arg("est"), py::arg("align") = "se3", py::arg("align_first") = 0,
        py::arg("segments") = false, py::arg("segment_gap") = 1.0, py::arg("max_dt") = 0.01,
        py::arg("rpe_delta") = 1,
        "ATE after alignment and RPE, as `pgdvio eval --json` (docs/evaluation.md). gt, est: trajectory files (TUM "
        "or EuRoC csv) or arrays of rows [t, px, py, pz, qx, qy, qz, qw]. align: se3 | sim3 | posyaw | origin | "
        "none. Returns a dict: rmse, mean, median, ..., rotation_deg, rpe");
  m.def("read_trajectory", [](const std::string& file) { return trajectory_rows(read_trajectory(file)); },
        py::arg("file"), "a TUM or EuRoC csv trajectory as rows [t, px, py, pz, qx, qy, qz, qw]");
  m.def("write_trajectory",
        [](const std::string& file, const py::array_t<double, py::array::c_style | py::array::forcecast>& rows) {
          write_tum_trajectory(file, rows_trajectory(rows));
        },
        py::arg("file"), py::arg("rows"), "writes rows [t, px, py, pz, qx, qy, qz, qw] as a TUM trajectory");
}

}  // namespace pgdvio::python
