#pragma once
// Removes what a command created if it does not finish: "no partial output left behind".
#include <filesystem>
#include <system_error>
#include <vector>

namespace pgdvio::app {

class OutputGuard {
 public:
  /// Registers a path the command is about to create. Existing paths are never registered,
  /// so a failure never deletes a user's own file.
  void track(const std::filesystem::path& p) {
    std::error_code ec;
    if (!std::filesystem::exists(p, ec)) paths_.push_back(p);
  }
  void commit() { paths_.clear(); }
  ~OutputGuard() {
    for (auto it = paths_.rbegin(); it != paths_.rend(); ++it) {
      std::error_code ec;
      std::filesystem::remove_all(*it, ec);
    }
  }

 private:
  std::vector<std::filesystem::path> paths_;
};

}  // namespace pgdvio::app
