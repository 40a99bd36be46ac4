// YAML binding of options structs through visit(): defaults kept, values read, unknown keys and
// bad values rejected with the key path and FILE:LINE.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "pgdvio/core/error.hpp"
#include "pgdvio/core/options.hpp"
#include "pgdvio/io/options_yaml.hpp"
#include "test_util.hpp"

namespace pgdvio {
namespace {

struct InnerOptions {
  int count = 3;                    ///< things
  std::vector<double> weights = {1.0, 2.0};  ///< unitless
  template <class V>
  void visit(V& v) {
    v("count", count, "number of things");
    v("weights", weights, "weights");
  }
};

struct OuterOptions {
  bool enabled = false;           ///< switch
  double sigma = 0.5;             ///< metres
  std::string name = "default";  ///< label
  InnerOptions inner;
  template <class V>
  void visit(V& v) {
    v("enabled", enabled, "switch");
    v("sigma", sigma, "noise, m");
    v("name", name, "label");
    v.section("inner", inner);
  }
};

std::string error_of(const std::string& yaml, OuterOptions& opts) {
  try {
    load_options(YAML::Load(yaml), opts, "test.yaml", "estimator");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(OptionsYaml, KeepsDefaultsAndReadsGivenValues) {
  OuterOptions o;
  load_options(YAML::Load("sigma: 0.25\ninner:\n  weights: [3, 4.5, 5]\n"), o, "t.yaml");
  EXPECT_FALSE(o.enabled);
  EXPECT_EQ(o.sigma, 0.25);
  EXPECT_EQ(o.name, "default");
  EXPECT_EQ(o.inner.count, 3);
  EXPECT_EQ(o.inner.weights, (std::vector<double>{3.0, 4.5, 5.0}));
}

TEST(OptionsYaml, EmptyNodeMeansDefaults) {
  OuterOptions o;
  load_options(YAML::Node(), o, "t.yaml");
  EXPECT_EQ(o.sigma, 0.5);
}

TEST(OptionsYaml, UnknownKeyNamesPathAndLine) {
  OuterOptions o;
  const std::string msg = error_of("sigma: 1\ninner:\n  count: 2\n  cuont: 4\n", o);
  EXPECT_NE(msg.find("test.yaml:4:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'estimator.inner.cuont'"), std::string::npos) << msg;
}

TEST(OptionsYaml, DuplicateKeyIsAnError) {
  OuterOptions o;
  const std::string msg = error_of("sigma: 1\ninner:\n  count: 2\n  count: 4\n", o);
  EXPECT_EQ(msg, "test.yaml:4: duplicate key 'estimator.inner.count'");
}

TEST(OptionsYaml, WrongTypesAreErrorsWithLine) {
  OuterOptions o;
  std::string msg = error_of("enabled: true\nsigma: fast\n", o);
  EXPECT_NE(msg.find("test.yaml:2: estimator.sigma: expected a number"), std::string::npos) << msg;
  msg = error_of("inner:\n  count: 2.5\n", o);
  EXPECT_NE(msg.find("test.yaml:2: estimator.inner.count: expected an integer"), std::string::npos)
      << msg;
  msg = error_of("enabled: maybe\n", o);
  EXPECT_NE(msg.find("estimator.enabled: expected true or false"), std::string::npos) << msg;
  msg = error_of("inner: 3\n", o);
  EXPECT_NE(msg.find("estimator.inner: expected a mapping"), std::string::npos) << msg;
  msg = error_of("inner:\n  weights: [1, x]\n", o);
  EXPECT_NE(msg.find("estimator.inner.weights: expected a list of numbers"), std::string::npos)
      << msg;
}

TEST(OptionsYaml, ListerAndWriterRoundTrip) {
  OuterOptions o;
  o.sigma = 0.125;
  o.name = "a \"quoted\" name";
  o.inner.weights = {};
  const auto fields = list_options(o);
  ASSERT_EQ(fields.size(), 5u);
  EXPECT_EQ(fields[3].path, "inner.count");
  EXPECT_EQ(fields[4].type, "list");
  OptionYamlWriter writer;
  o.visit(writer);
  OuterOptions back;
  back.inner.weights = {9.0};
  load_options(YAML::Load(writer.text()), back, "written.yaml");
  EXPECT_EQ(back.sigma, 0.125);
  EXPECT_EQ(back.name, o.name);
  EXPECT_TRUE(back.inner.weights.empty());
}

TEST(OptionsYaml, SyntaxErrorAndMissingFileAreInputErrors) {
  const TempDir dir;
  const std::string bad = dir.file("bad.yaml", "a: 1\nb: [1, 2\nc: 3\n");
  try {
    load_yaml_file(bad);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(bad + ":"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_yaml_file(dir.path() + "/absent.yaml"), InputError);
}

}  // namespace
}  // namespace pgdvio
