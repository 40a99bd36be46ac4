// libFuzzer target: the calibration reader (CID-SIMS, VCU-RVI and ORB-SLAM files, read with
// cv::FileStorage) and the distortion check that follows it.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_util.hpp"
#include "pgdvio/core/error.hpp"
#include "pgdvio/io/calibration.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = pgdvio::fuzz::scratch("calibration") / "calibration.yaml";
  pgdvio::fuzz::write_bytes(file, std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    (void)pgdvio::read_calibration_file(file.string());
  } catch (const pgdvio::InputError&) {
  }
  return 0;
}
