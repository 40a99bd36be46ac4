#include "pgdvio/io/source_profile.hpp"

#include <chrono>
#include <ctime>

namespace pgdvio {

double source_thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

double source_wall_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::size_t event_image_bytes(const SensorEvent& e) {
  const auto* f = std::get_if<RgbdFrame>(&e);
  if (!f) return 0;
  return f->color.total() * f->color.elemSize() + f->depth.total() * f->depth.elemSize();
}

std::optional<SensorEvent> TimedSource::next() {
  const double w0 = source_wall_ms(), c0 = source_thread_cpu_ms();
  std::optional<SensorEvent> e = inner_->next();
  const double wall = source_wall_ms() - w0, cpu = source_thread_cpu_ms() - c0;
  if (e) (std::holds_alternative<RgbdFrame>(*e) ? profile_.frames : profile_.imu).add(wall, cpu);
  profile_.wait.add(wall, cpu);
  return e;
}

}  // namespace pgdvio
