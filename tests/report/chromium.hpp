#pragma once
// Debian's headless Chromium, run the way DESIGN.md says renders WebGL here (SwiftShader), each
// time with a new empty profile. The report page records its own state on <body> (status,
// error count, plotted samples), so the DOM dump after load says whether it worked.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <string>

namespace pgdvio::test {

inline const char* kChromium = "/usr/bin/chromium";

inline bool have_chromium() { return ::access(kChromium, X_OK) == 0; }

class ScratchDir {
 public:
  ScratchDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / ("pgdvio_report_test_" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// Runs Chromium on `url` with `action` ("--dump-dom" or "--screenshot=FILE ..."); stdout goes to
/// `stdout_file`. Returns the exit code (-1 if it did not exit normally).
inline int run_chromium(const std::string& url, const std::string& action, const std::filesystem::path& scratch,
                        const std::filesystem::path& stdout_file) {
  const std::filesystem::path profile = scratch / ("profile" + std::to_string(std::rand()));
  std::filesystem::create_directories(profile);
  const std::string cmd = std::string("timeout 180 ") + kChromium +
                          " --headless --no-sandbox --use-gl=swiftshader --enable-unsafe-swiftshader"
                          " --disable-background-networking --no-first-run --hide-scrollbars"
                          " --user-data-dir=" + profile.string() + " --virtual-time-budget=5000 " + action + " '" +
                          url + "' >" + stdout_file.string() + " 2>" + (scratch / "chromium.err").string();
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The data-* attributes of <body> in a DOM dump ("status" -> "ready", "error-points" -> "583").
inline std::map<std::string, std::string> body_attributes(const std::string& dom) {
  std::map<std::string, std::string> out;
  const auto b = dom.find("<body ");
  if (b == std::string::npos) return out;
  const std::string attrs = dom.substr(b, dom.find('>', b) - b);
  const std::regex attr("data-([a-z-]+)=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(attrs.begin(), attrs.end(), attr); it != std::sregex_iterator(); ++it)
    out[(*it)[1]] = (*it)[2];
  return out;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace pgdvio::test
