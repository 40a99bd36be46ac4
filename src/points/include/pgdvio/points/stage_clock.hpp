#pragma once
// CPU time of the calling thread, for per-stage cost figures that do not depend on how busy the
// machine is (wall time also counts waiting for a core). Work that a library hands to its own
// worker threads (OpenCV's parallel_for_) is not counted: run OpenCV with one thread
// (cv::setNumThreads(1)) when the one-core cost is wanted.
#include <ctime>

namespace pgdvio {

/// Thread CPU time since an arbitrary origin, ms (CLOCK_THREAD_CPUTIME_ID).
inline double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

/// Adds the thread CPU time between construction and destruction to `sink`, ms.
class ScopedCpuTimer {
 public:
  explicit ScopedCpuTimer(double& sink) : sink_(sink), t0_(thread_cpu_ms()) {}
  ~ScopedCpuTimer() { sink_ += thread_cpu_ms() - t0_; }
  ScopedCpuTimer(const ScopedCpuTimer&) = delete;
  ScopedCpuTimer& operator=(const ScopedCpuTimer&) = delete;

 private:
  double& sink_;
  double t0_;
};

}  // namespace pgdvio
