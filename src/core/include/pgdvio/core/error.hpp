#pragma once
// Bad files and bad configuration raise InputError; the command line catches it, prints its
// one-line message, removes partial output and exits with code 2. The library never exits.
#include <stdexcept>
#include <string>

namespace pgdvio {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  /// "FILE:LINE: message" (line 0 = the file as a whole).
  InputError(const std::string& file, long line, const std::string& message)
      : std::runtime_error(line > 0 ? file + ":" + std::to_string(line) + ": " + message
                                    : file + ": " + message) {}
};

}  // namespace pgdvio
