// libFuzzer target: the configuration file as `pgdvio run` reads it: load_config, the estimator's
// section bound to EstimatorOptions, the option checks, and the sensor overrides applied to a
// calibration.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_util.hpp"
#include "options_check.hpp"
#include "pgdvio/core/error.hpp"
#include "pgdvio/estimator/estimator_options.hpp"
#include "pgdvio/io/calibration.hpp"
#include "pgdvio/io/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = pgdvio::fuzz::scratch("config") / "config.yaml";
  pgdvio::fuzz::write_bytes(file, std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    const pgdvio::Config config = pgdvio::load_config(file.string());
    pgdvio::EstimatorOptions opts;
    pgdvio::load_estimator_options(config, opts);
    pgdvio::app::check_estimator_options(opts, config);
    pgdvio::SensorCalibration calib;
    calib.camera.width = 64;
    calib.camera.height = 48;
    calib.camera.fx = calib.camera.fy = 50.0;
    calib.camera.cx = 31.5;
    calib.camera.cy = 23.5;
    pgdvio::apply_sensor_overrides(config.sensors, config.file, calib);
    pgdvio::check_sensor_calibration(calib, config.file);
    (void)pgdvio::config_to_yaml(config);
  } catch (const pgdvio::InputError&) {
  }
  return 0;
}
