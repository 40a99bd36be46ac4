// Suite files: what they hold once read, the errors that name the key and line, and the plan
// they expand into (runs, seeds, cache keys, fingerprints).
#include <gtest/gtest.h>

#include <set>

#include "pgdvio/core/error.hpp"
#include "pgdvio/suite/plan.hpp"
#include "pgdvio/suite/suite.hpp"
#include "suite_test_util.hpp"

namespace pgdvio::suite {
namespace {

using test::TempDir;

/// A scene file and a recording folder (only their existence and content matter here).
struct Files {
  TempDir tmp;
  Files() {
    tmp.write("scenes/room.yaml", "name: room\n");
    tmp.write("rec/groundtruth.txt", "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n");
    tmp.write("base.yaml", "dataset:\n  format: cid_sims\n");
  }
  std::string suite(const std::string& text) const { return tmp.write("suites/s.yaml", text).string(); }
};

std::string error_of(const std::string& file) {
  try {
    load_suite(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SuiteFile, ReadsSequencesDefaultsAndGrid) {
  const Files f;
  const Suite s = load_suite(f.suite(
      "name: study\nconfig: ../base.yaml\nmodes: [points, planes]\nseeds: [4, 5]\n"
      "simulate: {duration: 7, width: 320, height: 240}\n"
      "options:\n  estimator.planes.sigma_floor: [0.02, 0.05]\n"
      "evaluation: {max_drift: 5}\n"
      "sequences:\n  - scene: ../scenes/room.yaml\n  - {scene: ../scenes/room.yaml, name: room-long, duration: 20}\n"
      "  - {dataset: ../rec, seeds: [1]}\n"));
  EXPECT_EQ(s.name, "study");
  EXPECT_EQ(s.modes, (std::vector<std::string>{"points", "planes"}));
  EXPECT_EQ(s.seeds, (std::vector<long>{4, 5}));
  ASSERT_EQ(s.sequences.size(), 3u);
  EXPECT_EQ(s.sequences[0].name, "room");
  EXPECT_TRUE(s.sequences[0].simulated);
  EXPECT_EQ(s.sequences[0].simulate.scene, (f.tmp.path() / "scenes/room.yaml").string());
  EXPECT_EQ(s.sequences[0].simulate.duration, 7.0);
  EXPECT_EQ(s.sequences[0].simulate.width, 320);
  EXPECT_EQ(s.sequences[1].simulate.duration, 20.0);
  EXPECT_EQ(s.sequences[2].name, "rec");
  EXPECT_FALSE(s.sequences[2].simulated);
  EXPECT_EQ(s.sequences[2].groundtruth, (f.tmp.path() / "rec/groundtruth.txt").string());
  ASSERT_EQ(s.grid.size(), 1u);
  EXPECT_EQ(s.grid[0].key, "estimator.planes.sigma_floor");
  EXPECT_EQ(s.grid[0].values.size(), 2u);
  EXPECT_EQ(s.evaluation.max_drift_m, 5.0);
  EXPECT_EQ(s.evaluation.min_completeness, 0.5);
}

TEST(SuiteFile, ErrorsNameTheKeyAndLine) {
  const Files f;
  EXPECT_EQ(error_of(f.suite("modes: [points]\nsequences:\n  - scene: ../scenes/room.yaml\n    seeds: [1]\n"
                             "    scnee: x\n")),
            f.tmp.path().string() + "/suites/s.yaml:5: unknown key 'sequences.scnee' (known here: config, "
                                    "dataset, duration, groundtruth, height, imu_from_groundtruth, name, scene, "
                                    "seeds, sensors, width)");
  EXPECT_NE(error_of(f.suite("modes: [points, lines]\nsequences:\n  - scene: ../scenes/room.yaml\n"))
                .find("s.yaml:1: modes: 'lines': expected points, mono, planes or full"),
            std::string::npos);
  EXPECT_NE(error_of(f.suite("modes: [points]\nsequences:\n  - {scene: ../scenes/room.yaml, dataset: ../rec}\n"))
                .find(":3: sequences: give either scene:"),
            std::string::npos);
  EXPECT_NE(error_of(f.suite("modes: [points]\nsequences:\n  - scene: ../scenes/room.yaml\n"
                             "  - scene: ../scenes/room.yaml\n"))
                .find(":4: sequences: name 'room' appears twice"),
            std::string::npos);
  EXPECT_NE(error_of(f.suite("modes: [points]\nsequences:\n  - scene: ../scenes/none.yaml\n"))
                .find("none.yaml does not exist"),
            std::string::npos);
  EXPECT_NE(error_of(f.suite("modes: [points]\noptions:\n  sigma_floor: [1]\nsequences:\n  - scene: ../scenes/room.yaml\n"))
                .find(":3: options.sigma_floor: expected a dotted key"),
            std::string::npos);
  EXPECT_NE(error_of(f.suite("modes: [points]\n")).find("sequences: expected a non-empty list"), std::string::npos);
}

TEST(SuitePlan, OneRunPerSequenceModeVariantAndSeed) {
  const Files f;
  const Suite s = load_suite(f.suite(
      "config: ../base.yaml\nmodes: [points, planes]\nseeds: [1, 2, 3]\n"
      "options:\n  estimator.planes.sigma_floor: [0.02, 0.05]\n"
      "sequences:\n  - scene: ../scenes/room.yaml\n  - dataset: ../rec\n"));
  const Plan p = make_plan(s, {f.tmp.path() / "out", "", "/bin/true"});
  // Simulated: 3 seeds x 2 modes x 2 variants; the recording runs once per mode and variant.
  ASSERT_EQ(p.runs.size(), 12u + 4u);
  ASSERT_EQ(p.sequences.size(), 3u + 1u);
  std::set<std::string> ids, dirs, fingerprints, keys;
  for (const RunSpec& r : p.runs) {
    ids.insert(r.id);
    dirs.insert(r.dir);
    fingerprints.insert(r.fingerprint);
    EXPECT_TRUE(std::filesystem::exists(r.config));
  }
  for (const SequenceInstance& q : p.sequences) keys.insert(q.key);
  EXPECT_EQ(ids.size(), p.runs.size());
  EXPECT_EQ(dirs.size(), p.runs.size());
  EXPECT_EQ(fingerprints.size(), p.runs.size());
  EXPECT_EQ(keys.size(), p.sequences.size());
  EXPECT_EQ(p.runs[0].id, "room/points-v0/s1");
  EXPECT_EQ(p.sequences.back().kind, "recording");
  EXPECT_EQ(p.sequences.back().dataset, (f.tmp.path() / "rec").string());
  EXPECT_EQ(p.cache, (f.tmp.path() / "out/sequences").string());
  // The simulate command carries the seed and the scene; written and read back unchanged.
  EXPECT_EQ(p.sequences[1].make_args,
            (std::vector<std::string>{"simulate", "--scene", (f.tmp.path() / "scenes/room.yaml").string(), "--seed",
                                      "2"}));
  write_plan(p);
  const Plan q = read_plan(p.out);
  ASSERT_EQ(q.runs.size(), p.runs.size());
  EXPECT_EQ(q.runs[5].fingerprint, p.runs[5].fingerprint);
  EXPECT_EQ(q.sequences[1].make_args, p.sequences[1].make_args);
  EXPECT_EQ(q.variants[1].label(), "sigma_floor=0.05");
}

TEST(SuitePlan, CacheKeyFollowsTheSceneContent) {
  const Files f;
  const std::string file = f.suite("modes: [points]\nseeds: [1]\nsequences:\n  - scene: ../scenes/room.yaml\n");
  const std::string key = make_plan(load_suite(file), {f.tmp.path() / "o", "", "/bin/true"}).sequences[0].key;
  EXPECT_EQ(make_plan(load_suite(file), {f.tmp.path() / "o2", "", "/bin/true"}).sequences[0].key, key);
  f.tmp.write("scenes/room.yaml", "name: room\nseed: 3\n");
  EXPECT_NE(make_plan(load_suite(file), {f.tmp.path() / "o", "", "/bin/true"}).sequences[0].key, key);
}

}  // namespace
}  // namespace pgdvio::suite
