#pragma once
// Helpers shared by the suite tests: a temporary folder, running the built pgdvio, reading files
// (test_files.hpp), and a Markdown table cut out of a text.
#include <string>

#include "test_files.hpp"

namespace pgdvio::test {

/// The lines of `text` from the one starting with `begin` up to (not including) the first
/// blank line after it: one Markdown table.
inline std::string table_starting(const std::string& text, const std::string& begin) {
  const std::size_t a = text.find(begin);
  if (a == std::string::npos) return "";
  const std::size_t b = text.find("\n\n", a);
  return text.substr(a, b == std::string::npos ? std::string::npos : b - a + 1);
}

}  // namespace pgdvio::test
