// libFuzzer target: the simulator's scene parser and its geometric checks (docs/scene-format.md).
#include <cstddef>
#include <cstdint>
#include <string>

#include "pgdvio/core/error.hpp"
#include "pgdvio/sim/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)pgdvio::sim::parse_scene(text, "fuzz.yaml");
  } catch (const pgdvio::InputError&) {
    // The documented answer to a bad scene.
  }
  return 0;
}
