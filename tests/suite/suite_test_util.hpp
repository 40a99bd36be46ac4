#pragma once
// Helpers shared by the suite tests: a temporary folder, running the built pgdvio, reading files.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace pgdvio::test {

class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("pgdvio_suite_" + std::to_string(::getpid()) + "_" + std::to_string(counter()++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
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
  int code = -1;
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

inline std::string pgdvio_binary() { return std::string(PGDVIO_BINARY_DIR) + "/src/app/pgdvio"; }

inline ShellResult run_pgdvio(const std::string& args, const std::string& err_file = "/dev/null") {
  return shell(pgdvio_binary() + " " + args, err_file);
}

/// The lines of `text` from the one starting with `begin` up to (not including) the first
/// blank line after it: one Markdown table.
inline std::string table_starting(const std::string& text, const std::string& begin) {
  const std::size_t a = text.find(begin);
  if (a == std::string::npos) return "";
  const std::size_t b = text.find("\n\n", a);
  return text.substr(a, b == std::string::npos ? std::string::npos : b - a + 1);
}

}  // namespace pgdvio::test
