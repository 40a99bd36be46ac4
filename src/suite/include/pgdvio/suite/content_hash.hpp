#pragma once
// A 64-bit FNV-1a hash of bytes and files, as 16 hex digits: the cache key of a simulated
// sequence and the fingerprint of a run. Not cryptographic; the cache also stores what the key
// was made of and compares it before reusing an entry, so a collision cannot go unnoticed.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace pgdvio::suite {

class ContentHash {
 public:
  ContentHash& add(std::string_view bytes);
  /// The text, then a separator, so ("ab","c") and ("a","bc") differ.
  ContentHash& field(std::string_view text);
  /// The file's bytes; throws InputError when it cannot be read.
  ContentHash& file(const std::filesystem::path& path);
  std::string hex() const;

 private:
  std::uint64_t h_ = 14695981039346656037ull;
};

/// The whole file as a string; throws InputError when it cannot be read.
std::string read_file_text(const std::filesystem::path& path);

}  // namespace pgdvio::suite
