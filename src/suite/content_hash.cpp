#include "pgdvio/suite/content_hash.hpp"

#include <cstdio>
#include <fstream>
#include <iterator>

#include "pgdvio/core/error.hpp"

namespace pgdvio::suite {

ContentHash& ContentHash::add(std::string_view bytes) {
  for (const unsigned char c : bytes) {
    h_ ^= c;
    h_ *= 1099511628211ull;  // the 64-bit FNV prime
  }
  return *this;
}

ContentHash& ContentHash::field(std::string_view text) {
  add(text);
  return add(std::string_view("\x1f", 1));
}

ContentHash& ContentHash::file(const std::filesystem::path& path) { return field(read_file_text(path)); }

std::string ContentHash::hex() const {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
  return buf;
}

std::string read_file_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "cannot read");
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace pgdvio::suite
