// libFuzzer target: the TUM RGB-D folder reader. The input is the folder's lists, separated by
// "----" lines: rgb.txt, depth.txt, associate.txt, imu.txt ("<absent>" leaves a file out). The
// folder holds a fixed 8x6 TUM3.yaml and the images of image_fixtures.hpp; the source is opened
// as `pgdvio run` opens it and drained.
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
    const std::filesystem::path d = pgdvio::fuzz::scratch("tum");
    pgdvio::fuzz::write_image_fixtures(d, "rgb", "depth");
    std::ofstream(d / "TUM3.yaml") << "%YAML:1.0\nCamera.fx: 6.0\nCamera.fy: 6.0\nCamera.cx: 3.5\n"
                                      "Camera.cy: 2.5\nCamera.width: 8\nCamera.height: 6\n"
                                      "DepthMapFactor: 5000.0\n";
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path& dir = folder();
  const std::vector<std::string> parts = pgdvio::fuzz::split_parts(data, size, 4);
  const char* names[] = {"rgb.txt", "depth.txt", "associate.txt", "imu.txt"};
  for (int i = 0; i < 4; ++i) pgdvio::fuzz::place(dir / names[i], parts[i]);
  try {
    pgdvio::Config config;
    config.dataset.format = "tum";
    auto source = pgdvio::open_dataset(dir.string(), config);
    pgdvio::fuzz::drain(*source);
  } catch (const pgdvio::InputError&) {
  }
  return 0;
}
