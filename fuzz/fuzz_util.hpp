#pragma once
// Shared pieces of the fuzz targets: a scratch folder per process, the input split into the files
// of a dataset, and draining a source. A target lets only InputError pass: any other exception,
// an assert, a sanitizer report or a timeout is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "pgdvio/core/dataset_source.hpp"

namespace pgdvio::fuzz {

/// /tmp/pgdvio_fuzz_<target>_<pid>, created on first use and kept for the process's life.
inline const std::filesystem::path& scratch(const std::string& target) {
  static const std::filesystem::path dir = [&] {
    std::filesystem::path d = std::filesystem::temp_directory_path() /
                              ("pgdvio_fuzz_" + target + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline void write_bytes(const std::filesystem::path& p, std::string_view bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// The input as `n` files: parts are separated by a line "----" (the seed corpora show it).
/// Missing parts are empty; a part that is exactly "<absent>" means the file is not written.
inline std::vector<std::string> split_parts(const std::uint8_t* data, std::size_t size, std::size_t n) {
  std::vector<std::string> parts(n);
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t cut = i + 1 < n ? rest.find("\n----\n") : std::string_view::npos;
    parts[i] = std::string(rest.substr(0, cut));
    if (cut == std::string_view::npos) break;
    rest.remove_prefix(cut + 6);
  }
  return parts;
}

/// Writes `text` to `p`, or removes `p` when the text is "<absent>".
inline void place(const std::filesystem::path& p, const std::string& text) {
  std::error_code ec;
  if (text == "<absent>") {
    std::filesystem::remove(p, ec);
  } else {
    write_bytes(p, text);
  }
}

/// Pulls up to `limit` events (frames are decoded when pulled).
inline void drain(DatasetSource& source, int limit = 400) {
  for (int i = 0; i < limit; ++i) {
    if (!source.next()) return;
  }
}

}  // namespace pgdvio::fuzz
