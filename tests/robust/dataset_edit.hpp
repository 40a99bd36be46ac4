#pragma once
// A clean simulated CID-SIMS sequence made once per test binary, and copies of it edited into the
// bad inputs of docs/robustness.md.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "io/test_util.hpp"

namespace pgdvio::robust {

namespace fs = std::filesystem;

inline std::vector<std::string> read_lines(const std::string& p) {
  std::vector<std::string> out;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

inline void write_lines(const std::string& p, const std::vector<std::string>& lines) {
  std::ofstream out(p, std::ios::trunc);
  for (const std::string& l : lines) out << l << "\n";
}

inline std::vector<std::string> fields(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> f;
  for (std::string s; in >> s;) f.push_back(s);
  return f;
}

/// Index of the n-th data row (not a comment) of `lines`.
inline std::size_t data_row(const std::vector<std::string>& lines, int n) {
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (!lines[i].empty() && lines[i][0] != '#' && n-- == 0) return i;
  ADD_FAILURE() << "no data row " << n;
  return 0;
}

/// The simulated sequence every case starts from: 6 s of the office scene at 160x120.
class SequenceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    base_dir_ = new TempDir;
    base_ = base_dir_->path() + "/base";
    const CliResult r = run_cli("simulate --scene " + std::string(PGDVIO_SOURCE_DIR) +
                                    "/scenes/office.yaml --duration 6 --width 160 --height 120 --out " + base_,
                                base_dir_->path());
    ASSERT_EQ(r.code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    delete base_dir_;
    base_dir_ = nullptr;
  }

  /// A fresh copy of the sequence to edit.
  std::string copy() {
    const std::string dst = tmp_.path() + "/seq" + std::to_string(copies_++);
    fs::copy(base_, dst, fs::copy_options::recursive);
    return dst;
  }
  std::string out() const { return tmp_.path() + "/out"; }
  /// `pgdvio run` on `dataset` into out(), with extra arguments.
  CliResult run(const std::string& dataset, const std::string& extra = "") {
    return run_cli("run --quiet --dataset " + dataset + " --out " + out() + " " + extra, tmp_.path());
  }
  /// `pgdvio run` with a config holding `yaml`.
  CliResult run_with_config(const std::string& dataset, const std::string& yaml, const std::string& extra = "") {
    return run(dataset, "--config " + tmp_.file("config.yaml", yaml) + " " + extra);
  }
  /// The colour (0) or depth (1) image of frame n, as a path.
  std::string image_of(const std::string& seq, int n, int which) {
    const std::vector<std::string> lines = read_lines(seq + "/associations.txt");
    return seq + "/" + fields(lines[data_row(lines, n)])[which == 0 ? 1 : 3];
  }

  TempDir tmp_;
  int copies_ = 0;
  static inline TempDir* base_dir_ = nullptr;
  static inline std::string base_;
};

}  // namespace pgdvio::robust
