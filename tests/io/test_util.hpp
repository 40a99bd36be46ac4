#pragma once
// Helpers for io tests: a temporary folder removed at the end, text files written into it, and
// the built `pgdvio` binary run as a command.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace pgdvio {

class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("pgdvio_io_test_" + std::to_string(rd()) + "_" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string path() const { return path_.string(); }
  /// Writes `text` to `name` (sub-folders created) and returns the full path.
  std::string file(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }

 private:
  std::filesystem::path path_;
};

/// Runs the built `pgdvio` with `args` (stdout to `stdout_file`, stderr to `stderr_file`); its exit
/// code, or -1 if it did not exit normally.
inline int run_pgdvio(const std::string& args, const std::string& stdout_file = "/dev/null",
                      const std::string& stderr_file = "/dev/null") {
  const std::string cmd =
      std::string(PGDVIO_BINARY_DIR) + "/src/app/pgdvio " + args + " 2>" + stderr_file + " >" + stdout_file;
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::string shared_data() { return PGDVIO_SHARED_DATA; }
inline bool have_shared_data() { return std::filesystem::is_directory(PGDVIO_SHARED_DATA); }

#define PGDVIO_REQUIRE_SHARED_DATA()                                               \
  do {                                                                             \
    if (!::pgdvio::have_shared_data())                                             \
      GTEST_SKIP() << "fixtures folder " << PGDVIO_SHARED_DATA << " absent";       \
  } while (0)

}  // namespace pgdvio
