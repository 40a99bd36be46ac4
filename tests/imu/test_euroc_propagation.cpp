// Real data: EuRoC MH_01 IMU propagated for 1 s from the ground-truth state with the true biases
// must land at least as close to the truth as a plain midpoint integrator does (fixture README).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pgdvio/imu/propagator.hpp"

namespace pgdvio {
namespace {

std::vector<std::vector<double>> read_csv(const std::string& path, std::vector<Timestamp>* stamps) {
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    long long t = 0;
    ss >> t;
    std::vector<double> v;
    double d;
    while (ss >> d) v.push_back(d);
    stamps->push_back(t);
    rows.push_back(v);
  }
  return rows;
}

/// The plain midpoint integrator the fixture's reference figures come from: mean rate over each
/// sample interval, trapezoidal specific force in {G}.
ImuState midpoint(const ImuState& x0, const std::vector<Timestamp>& t, const std::vector<std::vector<double>>& m,
                  Timestamp t1, double g) {
  ImuState x = x0;
  size_t i = std::lower_bound(t.begin(), t.end(), x0.t) - t.begin();
  for (; i + 1 < t.size() && t[i + 1] <= t1; ++i) {
    const double dt = ns_to_seconds(t[i + 1] - t[i]);
    const Vec3 w = 0.5 * (Vec3(m[i][0], m[i][1], m[i][2]) + Vec3(m[i + 1][0], m[i + 1][1], m[i + 1][2])) - x.bg;
    const Mat3 R0 = x.R_ItoG();
    const Mat3 R1 = R0 * exp_so3(w * dt);
    const Vec3 acc = 0.5 * (R0 * (Vec3(m[i][3], m[i][4], m[i][5]) - x.ba) +
                            R1 * (Vec3(m[i + 1][3], m[i + 1][4], m[i + 1][5]) - x.ba)) + Vec3(0, 0, -g);
    x.p_IinG += x.v_IinG * dt + 0.5 * acc * dt * dt;
    x.v_IinG += acc * dt;
    x.R_GtoI = R1.transpose();
  }
  return x;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (pos - i) * (v[i + 1] - v[i]);
}

TEST(EurocPropagation, OneSecondWindowsMatchGroundTruth) {
  const std::string dir = std::string(PGDVIO_SHARED_DATA) + "/euroc_mh01_imu_gt";
  if (!std::filesystem::exists(dir + "/imu0.csv")) GTEST_SKIP() << "fixture absent: " << dir;
  std::vector<Timestamp> t_imu, t_gt;
  const auto imu = read_csv(dir + "/imu0.csv", &t_imu);
  const auto gt = read_csv(dir + "/groundtruth.csv", &t_gt);
  // Standard gravity (with 9.81: 2.60 cm median, 5.12 cm max, for both integrators).
  const double g = 9.80665;
  Propagator prop(ImuNoise{}, g);
  for (size_t i = 0; i < imu.size(); ++i)
    prop.feed(ImuSample{t_imu[i], Vec3(imu[i][0], imu[i][1], imu[i][2]),
                        Vec3(imu[i][3], imu[i][4], imu[i][5])});
  auto state_at = [&](size_t j) {
    const auto& g = gt[j];
    ImuState x;
    x.t = t_gt[j];
    x.p_IinG = Vec3(g[0], g[1], g[2]);
    x.R_GtoI = Eigen::Quaterniond(g[3], g[4], g[5], g[6]).normalized().toRotationMatrix().transpose();
    x.v_IinG = Vec3(g[7], g[8], g[9]);
    x.bg = Vec3(g[10], g[11], g[12]);
    x.ba = Vec3(g[13], g[14], g[15]);
    return x;
  };
  std::vector<double> pos_err, rot_err_deg, mid_pos_err, mid_rot_err_deg;
  for (size_t j = 0; j < gt.size(); j += 50) {
    const Timestamp t1 = t_gt[j] + kNanosPerSecond;
    if (t_gt[j] < t_imu.front() || t1 > t_imu.back()) continue;
    size_t k = j;
    while (k < gt.size() && t_gt[k] < t1) ++k;
    ASSERT_LT(k, gt.size());
    const ImuState truth = state_at(k);
    const auto r = prop.predict(state_at(j), t_gt[k]);
    ASSERT_TRUE(r.has_value());
    pos_err.push_back((r->p_IinG - truth.p_IinG).norm());
    rot_err_deg.push_back(log_so3(r->R_GtoI * truth.R_GtoI.transpose()).norm() * 180.0 / M_PI);
    const ImuState mid = midpoint(state_at(j), t_imu, imu, t_gt[k], g);
    mid_pos_err.push_back((mid.p_IinG - truth.p_IinG).norm());
    mid_rot_err_deg.push_back(log_so3(mid.R_GtoI * truth.R_GtoI.transpose()).norm() * 180.0 / M_PI);
  }
  ASSERT_EQ(pos_err.size(), 31u);
  const double med = quantile(pos_err, 0.5), p90 = quantile(pos_err, 0.9);
  const double mx = *std::max_element(pos_err.begin(), pos_err.end());
  const double rmed = quantile(rot_err_deg, 0.5), rp90 = quantile(rot_err_deg, 0.9);
  std::printf("EuRoC MH_01 1 s windows (31): position median %.4f m, p90 %.4f m, max %.4f m; "
              "rotation median %.4f deg, p90 %.4f deg\n", med, p90, mx, rmed, rp90);
  const double mid_rmed = quantile(mid_rot_err_deg, 0.5);
  std::printf("midpoint integrator: position median %.4f m, p90 %.4f m, max %.4f m; rotation "
              "median %.4f deg\n", quantile(mid_pos_err, 0.5), quantile(mid_pos_err, 0.9),
              *std::max_element(mid_pos_err.begin(), mid_pos_err.end()), mid_rmed);
  // The fixture's reference figures (cm / degrees, rounded as published).
  EXPECT_LE(med, 0.026);
  EXPECT_LE(p90, 0.042);
  EXPECT_LE(mx, 0.051);
  EXPECT_LE(rp90, 0.18);
  // The published 0.08° median is the midpoint integrator's 0.083° rounded: the honest bar is
  // that integrator itself, recomputed here on the same windows.
  EXPECT_LE(rmed, mid_rmed + 1e-4);
  EXPECT_LE(rmed, 0.085);
}

}  // namespace
}  // namespace pgdvio
