// pgdvio.Simulation, pgdvio.Dataset (event iterators yielding numpy arrays) and
// pgdvio.run_dataset (a whole recording through the estimator, as `pgdvio run` does).
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "pgdvio/recording.hpp"
#include "pgdvio/simulation.hpp"

namespace pgdvio::python {
namespace {

/// ("imu", row (7,)) or ("frame", t_s, colour, depth); StopIteration at the end.
py::tuple event_tuple(DatasetSource& source) {
  std::optional<SensorEvent> ev;
  {
    py::gil_scoped_release release;  // rendering or decoding a frame takes a while
    ev = source.next();
  }
  if (!ev) throw py::stop_iteration();
  if (const auto* s = std::get_if<ImuSample>(&*ev)) return py::make_tuple("imu", imu_row(*s));
  const RgbdFrame& f = std::get<RgbdFrame>(*ev);
  return py::make_tuple("frame", ns_to_seconds(f.t), image_array(f.color), image_array(f.depth));
}

/// A recording opened from disk, with what the Python side needs of it.
struct PyDataset {
  Recording rec;
};

const char* kEvents =
    "Iterating yields the events in time order: ('imu', row) with row = [t_s, gx, gy, gz, ax, ay, az], or "
    "('frame', t_s, color, depth) with BGR uint8 colour and float32 depth in metres";

}  // namespace

void bind_sources(py::module_& m) {
  py::class_<SimulatedRecording>(m, "Simulation",
                                 (std::string("A simulated RGB-D + IMU sequence in memory (pgdvio/simulation.hpp). ") +
                                  kEvents).c_str())
      .def(py::init([](const std::string& scene, double duration, std::int64_t seed, int width, int height,
                       const std::string& sensors) {
             sim::SimulationOverrides o;
             o.duration = duration, o.seed = seed, o.width = width, o.height = height;
             return std::make_unique<SimulatedRecording>(scene, o, sensors);
           }),
           py::arg("scene"), py::arg("duration") = -1.0, py::arg("seed") = -1, py::arg("width") = 0,
           py::arg("height") = 0, py::arg("sensors") = "",
           "scene: a scene file (docs/scene-format.md); duration: s (-1 = the whole trajectory); seed: -1 = the "
           "scene's; width/height: pixels (0 = the scene's); sensors: exact | kinect_v1 | realsense_d455")
      .def_property_readonly("calibration", &SimulatedRecording::calibration,
                             "the calibration as written (what an estimator is given)")
      .def("ground_truth", [](const SimulatedRecording& s) { return trajectory_rows(s.ground_truth()); },
           "camera in {G} at every frame, rows [t, px, py, pz, qx, qy, qz, qw] (groundtruth.txt)")
      .def("__len__", [](const SimulatedRecording& s) { return s.simulation().frame_count(); }, "frames")
      .def("__iter__", [](py::object self) { return self; })
      .def("__next__", [](SimulatedRecording& s) { return event_tuple(s.source()); });

  py::class_<PyDataset>(m, "Dataset", (std::string("A recording on disk, opened as `pgdvio run` opens it. ") + kEvents).c_str())
      .def(py::init([](const std::string& path, const std::string& config, const std::string& mode) {
             return std::make_unique<PyDataset>(PyDataset{open_recording(path, config, mode)});
           }),
           py::arg("path"), py::arg("config") = "", py::arg("mode") = "",
           "path: CID-SIMS or TUM folder, simulator output, ROS1 bag; config: a config file (docs/config.md)")
      .def_property_readonly("calibration", [](const PyDataset& d) { return d.rec.source->calibration(); })
      .def_property_readonly("kind", [](const PyDataset& d) { return std::string(dataset_kind_name(d.rec.kind)); })
      .def_property_readonly("ground_truth_file", [](const PyDataset& d) { return d.rec.ground_truth; })
      .def_property_readonly("ground_truth_frame", [](const PyDataset& d) {
        return std::string(d.rec.ground_truth_frame == PoseFrame::kImu ? "imu" : "camera");
      })
      .def_property_readonly("mode", [](const PyDataset& d) { return d.rec.options.mode; })
      .def("__iter__", [](py::object self) { return self; })
      .def("__next__", [](PyDataset& d) { return event_tuple(*d.rec.source); });

  m.def("run_dataset",
        [](const std::string& path, const std::string& config, const std::string& mode) {
          Recording rec = open_recording(path, config, mode);
          RecordingRun run;
          {
            py::gil_scoped_release release;
            run = run_recording(rec);
          }
          py::dict d;
          d["poses"] = pose_rows(run.poses);
          d["frame"] = run.frame == PoseFrame::kImu ? "imu" : "camera";
          d["mode"] = rec.options.mode;
          d["initialized"] = run.initialized;
          d["init_status"] = run.init_status;
          d["ground_truth_file"] = rec.ground_truth;
          d["stats"] = stats_dict(run.stats);
          d["health"] = health_dict(run.health, run.stats);
          d["planes"] = plane_map_list(run.planes);
          d["summary"] = py::module_::import("json").attr("loads")(run.summary.dump());
          return d;
        },
        py::arg("path"), py::arg("config") = "", py::arg("mode") = "",
        "Runs a whole recording (as `pgdvio run`, without writing files): a dict with poses (N, 8) in the "
        "ground truth's frame, stats, health, planes, and summary (summary.json as `pgdvio run` writes it)");
}

}  // namespace pgdvio::python
