#include "pgdvio/sim/writer.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "pgdvio/core/error.hpp"
#include "pgdvio/png/png_encoder.hpp"
#include "pgdvio/sim/source.hpp"

namespace pgdvio::sim {

namespace fs = std::filesystem;

namespace {

class TextFile {
 public:
  explicit TextFile(const fs::path& p) : path_(p.string()), out_(p) {
    if (!out_) throw InputError(path_, 0, "cannot create file");
  }
  void line(const std::string& s) { out_ << s << '\n'; }
  void close() {
    out_.close();
    if (!out_) throw InputError(path_, 0, "write failed");
  }

 private:
  std::string path_;
  std::ofstream out_;
};

std::string pose_text(const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return fmt::format("{:.9f} {:.9f} {:.9f} {:.9f} {:.9f} {:.9f} {:.9f}", p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w());
}

void write_imu(const Simulation& sim, const fs::path& dir) {
  TextFile imu(dir / "imu.txt"), gt(dir / "imu_state_gt.txt");
  imu.line("# t gx gy gz ax ay az (IMU clock s, rad/s, m/s^2)");
  gt.line("# t px py pz qx qy qz qw vx vy vz bgx bgy bgz bax bay baz (IMU in G)");
  for (std::size_t i = 0; i < sim.imu().size(); ++i) {
    const ImuSample& s = sim.imu()[i];
    imu.line(fmt::format("{} {:.9f} {:.9f} {:.9f} {:.9f} {:.9f} {:.9f}", seconds_text(s.t), s.gyro.x(),
                         s.gyro.y(), s.gyro.z(), s.accel.x(), s.accel.y(), s.accel.z()));
    const ImuStateGt& g = sim.imu_states()[i];
    gt.line(fmt::format("{} {} {:.9f} {:.9f} {:.9f} {:.9f} {:.9f} {:.9f} {:.9f} {:.9f} {:.9f}", seconds_text(g.t),
                        pose_text(g.p_IinG, g.R_ItoG), g.v_IinG.x(), g.v_IinG.y(), g.v_IinG.z(), g.bg.x(), g.bg.y(),
                        g.bg.z(), g.ba.x(), g.ba.y(), g.ba.z()));
  }
  imu.close();
  gt.close();
}

// pgdvio's own encoder (src/io/png: libdeflate, the Sub filter, level 1) writes the same pixels
// as cv::imwrite at about half its CPU time, the largest cost of `simulate`; the files differ in
// bytes from OpenCV's (another deflate, one IDAT chunk) and are about 8 % smaller.
void write_png(const fs::path& p, const cv::Mat& m) {
  if (!png::write_file(p.string(), m)) throw InputError(p.string(), 0, "cannot write image");
}

/// Renders frame k and writes its colour and depth PNGs.
void write_frame_images(const SimulatedSource& source, const Simulation& sim, const fs::path& dir, std::size_t k) {
  RgbdFrame f = source.render_frame(k);
  write_png(dir / "color" / (stamp_name(f.t) + ".png"), f.color);
  thread_local cv::Mat depth_mm;  // kept: a fresh image per frame costs page faults
  f.depth.convertTo(depth_mm, CV_16UC1, 1000.0);
  write_png(dir / "depth" / (stamp_name(sim.depth_stamp(k)) + ".png"), depth_mm);
}

/// PNG encoding costs more than rendering, so `threads` workers each take the next frame,
/// render it and write both images. A frame depends on its index alone (Renderer: the noise is
/// keyed by (seed, k)), so the files are the same for any thread count. Each worker holds one
/// frame, so memory does not grow with the sequence. The first error stops the workers and is
/// rethrown here; progress is reported on this thread as frames complete.
void write_images(const Simulation& sim, const fs::path& dir, const Progress& progress, int threads) {
  const SimulatedSource source(sim);
  const std::size_t n = sim.frame_count();
  const int workers = std::max(1, std::min<int>(threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency()),
                                                static_cast<int>(std::max<std::size_t>(n, 1))));
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex m;
  std::condition_variable cv;
  std::size_t done = 0;
  int running = workers;
  std::exception_ptr error;
  auto work = [&] {
    for (std::size_t k; !failed && (k = next++) < n;) {
      try {
        write_frame_images(source, sim, dir, k);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
        failed = true;
      }
      const std::lock_guard<std::mutex> lock(m);
      ++done;
      cv.notify_one();
    }
    const std::lock_guard<std::mutex> lock(m);
    --running;
    cv.notify_one();
  };
  std::vector<std::thread> pool;
  for (int i = 0; i < workers; ++i) pool.emplace_back(work);
  {
    std::unique_lock<std::mutex> lock(m);
    for (std::size_t shown = 0; running > 0 || shown < done;) {
      cv.wait(lock, [&] { return done > shown || running == 0; });
      if (done > shown && progress && !failed) {
        shown = done;
        lock.unlock();
        progress(shown, n);
        lock.lock();
      } else {
        shown = done;
      }
    }
  }
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace

std::string stamp_name(Timestamp t) {
  const std::string s = seconds_text(t);
  return s.substr(0, s.size() - 3);  // whole microseconds: drop the last three digits
}

std::string calibration_yaml(const SensorCalibration& c) {
  cv::FileStorage fsw(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fsw << "gyroscope_noise_density" << c.imu.gyro_noise;
  fsw << "gyroscope_random_walk" << c.imu.gyro_walk;
  fsw << "accelerometer_noise_density" << c.imu.accel_noise;
  fsw << "accelerometer_random_walk" << c.imu.accel_walk;
  fsw << "imu_rate" << c.imu.rate_hz;
  fsw << "depth_factor" << 1000;
  fsw << "cam_width" << c.camera.width;
  fsw << "cam_height" << c.camera.height;
  fsw << "cam_k" << cv::Mat((cv::Mat_<double>(4, 1) << c.camera.fx, c.camera.fy, c.camera.cx, c.camera.cy));
  // 4 radtan coefficients as CID-SIMS writes them; k3 (fifth, OpenCV order) and the
  // equidistant model only when the camera has them, so older files stay as they were.
  const CameraModel& m = c.camera;
  if (m.distortion == DistortionModel::kEquidistant) {
    fsw << "distortion_model" << distortion_model_name(m.distortion);
    fsw << "cam_d" << cv::Mat((cv::Mat_<double>(4, 1) << m.k1, m.k2, m.k3, m.k4));
  } else if (m.k3 != 0.0) {
    fsw << "cam_d" << cv::Mat((cv::Mat_<double>(5, 1) << m.k1, m.k2, m.p1, m.p2, m.k3));
  } else {
    fsw << "cam_d" << cv::Mat((cv::Mat_<double>(4, 1) << m.k1, m.k2, m.p1, m.p2));
  }
  cv::Mat T = cv::Mat::eye(4, 4, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) T.at<double>(r, k) = c.R_ItoC(r, k);
    T.at<double>(r, 3) = c.p_IinC(r);
  }
  fsw << "T_ItoC" << T;
  fsw << "timeshift_CtoI" << ns_to_seconds(c.time_offset);
  fsw << "T_DtoC" << cv::Mat(cv::Mat::eye(4, 4, CV_64F));
  return fsw.releaseAndGetString();
}

std::string imu_axes_yaml(const ImuAxisErrors& e) {
  cv::FileStorage fsw(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  cv::Mat Mg(3, 3, CV_64F), Ma(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      Mg.at<double>(r, c) = e.M_gyro(r, c);
      Ma.at<double>(r, c) = e.M_accel(r, c);
    }
  fsw << "gyro_axes" << Mg;    // reading = gyro_axes · true rate + bias + noise
  fsw << "accel_axes" << Ma;   // reading = accel_axes · true specific force + bias + noise
  return fsw.releaseAndGetString();
}

std::string planes_json(const Simulation& sim) {
  nlohmann::ordered_json j;
  j["frame"] = "G";
  j["origin_in_scene"] = {sim.origin_shift().x(), sim.origin_shift().y(), sim.origin_shift().z()};
  j["convention"] = "n . x = d for x on the plane, d >= 0, closest point n*d";
  j["planes"] = nlohmann::ordered_json::array();
  for (const PlaneGt& p : sim.geometry().planes()) {
    nlohmann::ordered_json e;
    e["id"] = p.id;
    e["kind"] = p.kind;
    e["source"] = p.source;
    e["normal"] = {p.n.x(), p.n.y(), p.n.z()};
    e["d"] = p.d;
    nlohmann::ordered_json poly = nlohmann::ordered_json::array();
    for (const auto& v : p.polygon) poly.push_back({v.x(), v.y(), v.z()});
    e["polygon"] = poly;
    j["planes"].push_back(e);
  }
  return j.dump(1) + "\n";
}

void write_cid_sims(const Simulation& sim, const std::string& dir_str, const Progress& progress, int threads) {
  const fs::path dir(dir_str);
  std::error_code ec;
  fs::create_directories(dir / "color", ec);
  fs::create_directories(dir / "depth", ec);
  if (!fs::is_directory(dir / "color") || !fs::is_directory(dir / "depth"))
    throw InputError(dir_str, 0, "cannot create output folders");
  {
    TextFile f(dir / "calibration.yaml");
    f.line(calibration_yaml(sim.written_calibration()));
    f.close();
    TextFile t(dir / "calibration_true.yaml");
    t.line(calibration_yaml(sim.true_calibration()));
    t.close();
    TextFile p(dir / "planes_gt.json");
    p.line(planes_json(sim));
    p.close();
    TextFile s(dir / "scene.yaml");
    s.line(sim.scene().yaml_text);
    s.close();
  }
  write_imu(sim, dir);
  if (!sim.imu_axis_errors().identity) {
    TextFile a(dir / "imu_axes_true.yaml");
    a.line(imu_axes_yaml(sim.imu_axis_errors()));
    a.close();
  }
  TextFile assoc(dir / "associations.txt"), gt(dir / "groundtruth.txt");
  gt.line("# t tx ty tz qx qy qz qw (camera in G, camera clock)");
  for (std::size_t k = 0; k < sim.frame_count(); ++k) {
    const std::string name = stamp_name(sim.frame_stamp(k));
    // The depth image carries its own exposure stamp, as Kinect folders do (associate.py pairs).
    const std::string depth_name = stamp_name(sim.depth_stamp(k));
    assoc.line(name + " color/" + name + ".png " + depth_name + " depth/" + depth_name + ".png");
    const CameraMotion m = sim.camera_at_frame(k);
    gt.line(name + " " + pose_text(m.p_CinG, m.R_CtoG));
  }
  write_images(sim, dir, progress, threads);
  assoc.close();
  gt.close();
}

}  // namespace pgdvio::sim
