// libFuzzer target: the CID-SIMS folder reader (also the simulator's output format). The input
// is associations.txt, imu.txt and calibration.yaml separated by "----" lines ("<absent>" leaves
// a file out); the folder holds the images of image_fixtures.hpp. The source is opened as
// `pgdvio run` opens it and drained.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz_util.hpp"
#include "image_fixtures.hpp"
#include "pgdvio/core/error.hpp"
#include "pgdvio/io/dataset.hpp"

namespace {

const std::filesystem::path& folder() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = pgdvio::fuzz::scratch("cid_sims");
    pgdvio::fuzz::write_image_fixtures(d, "color", "depth");
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path& dir = folder();
  const std::vector<std::string> parts = pgdvio::fuzz::split_parts(data, size, 3);
  const char* names[] = {"associations.txt", "imu.txt", "calibration.yaml"};
  for (int i = 0; i < 3; ++i) pgdvio::fuzz::place(dir / names[i], parts[i]);
  try {
    pgdvio::Config config;
    config.dataset.format = "cid_sims";
    auto source = pgdvio::open_dataset(dir.string(), config);
    pgdvio::fuzz::drain(*source);
  } catch (const pgdvio::InputError&) {
  }
  return 0;
}
