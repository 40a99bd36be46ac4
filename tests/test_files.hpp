#pragma once
// Test helpers for files and commands: a temporary folder removed with the object, text files
// read and written, a shell command or the built pgdvio run with its stdout captured.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace pgdvio::test {

/// A fresh directory under the system temp folder, removed with the object.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "pgdvio_test") {
    path_ = std::filesystem::temp_directory_path() /
            (prefix + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter()++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// Writes `text` to `name` below the folder (sub-folders created); the file's path.
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p;
  }

 private:
  static int& counter() {
    static int c = 0;
    return c;
  }
  std::filesystem::path path_;
};

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

struct ShellResult {
  int code = -1;  ///< exit code, -1 if the command did not exit normally
  std::string out;
};

/// Runs a shell command; stdout captured, stderr to `err_file`.
inline ShellResult shell(const std::string& cmd, const std::string& err_file = "/dev/null") {
  ShellResult r;
  FILE* p = popen((cmd + " 2>" + err_file).c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

#ifdef PGDVIO_BINARY_DIR
inline std::string pgdvio_binary() { return std::string(PGDVIO_BINARY_DIR) + "/src/app/pgdvio"; }

/// Runs the built pgdvio with `args`; stdout captured, stderr to `err_file`.
inline ShellResult run_pgdvio(const std::string& args, const std::string& err_file = "/dev/null") {
  return shell(pgdvio_binary() + " " + args, err_file);
}
#endif

}  // namespace pgdvio::test
