#pragma once
// Runs the built `pgdvio` like a user does and keeps what it printed on stderr, so the tests can
// hold it to the bad-input contract (docs/robustness.md): exit code 2, exactly one error line
// that says what is wrong, and no output folder left behind.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace pgdvio::robust {

struct CliResult {
  int code = -1;      ///< exit code, -1 if it did not exit normally (a crash)
  std::string err;    ///< everything on stderr
};

inline std::string read_text(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

/// `scratch` holds the captured stderr; stdout goes to `stdout_file`; `env` ("NAME=value ...")
/// is set for the command only.
inline CliResult run_cli(const std::string& args, const std::string& scratch,
                         const std::string& stdout_file = "/dev/null", const std::string& env = "") {
  const std::string err = scratch + "/stderr.txt";
  const std::string cmd = (env.empty() ? "" : "env " + env + " ") + std::string(PGDVIO_BINARY_DIR) +
                          "/src/app/pgdvio " + args + " 2>" + err + " >" + stdout_file;
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = read_text(err);
  return r;
}

inline std::vector<std::string> lines_with(const std::string& text, const std::string& needle) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.find(needle) != std::string::npos) out.push_back(line);
  return out;
}

/// The contract for input that cannot be used: code 2, one "error:" line naming `what`, no
/// "internal error", and `out` (if given) not created.
inline void expect_refused(const CliResult& r, const std::string& what, const std::string& out = "") {
  EXPECT_EQ(r.code, 2) << r.err;
  const std::vector<std::string> errors = lines_with(r.err, "error:");
  ASSERT_EQ(errors.size(), 1u) << r.err;
  EXPECT_NE(errors[0].find(what), std::string::npos) << "expected '" << what << "' in: " << errors[0];
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  if (!out.empty()) {
    EXPECT_FALSE(std::filesystem::exists(out)) << out << " left behind";
  }
}

}  // namespace pgdvio::robust
