// The option grid: the cross product in the suite's order, and a variant's configuration file
// that `pgdvio run` reads back with the variant's values (a misspelt key fails with its name).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "pgdvio/core/error.hpp"
#include "pgdvio/estimator/estimator_options.hpp"
#include "pgdvio/io/config.hpp"
#include "pgdvio/suite/option_grid.hpp"
#include "suite_test_util.hpp"

namespace pgdvio::suite {
namespace {

GridAxis axis(const std::string& key, const std::vector<std::string>& values) {
  GridAxis a{key, {}};
  for (const std::string& v : values) a.values.push_back(YAML::Load(v));
  return a;
}

TEST(OptionGrid, CrossProductFirstAxisSlowest) {
  const std::vector<Variant> v =
      expand_grid({axis("estimator.planes.sigma_floor", {"0.02", "0.05"}), axis("estimator.max_clones", {"8", "11", "15"})});
  ASSERT_EQ(v.size(), 6u);
  EXPECT_EQ(v[0].label(), "sigma_floor=0.02, max_clones=8");
  EXPECT_EQ(v[2].label(), "sigma_floor=0.02, max_clones=15");
  EXPECT_EQ(v[3].label(), "sigma_floor=0.05, max_clones=8");
  EXPECT_EQ(expand_grid({}).size(), 1u);
  EXPECT_EQ(expand_grid({})[0].label(), "");
}

TEST(OptionGrid, VariantConfigReadsBackWithItsValues) {
  const test::TempDir tmp;
  const auto base = tmp.write("base.yaml",
                              "dataset:\n  format: cid_sims\nestimator:\n  planes:\n    max_planes: 12\n");
  Variant v;
  v.values = {{"estimator.planes.sigma_floor", "0.02"}, {"estimator.init.window", "0.7"}};
  const auto out = tmp.path() / "configs/v.yaml";
  write_variant_config(base.string(), v, out);
  const Config c = load_config(out.string());
  EXPECT_EQ(c.dataset.format, "cid_sims");
  EstimatorOptions o;
  load_estimator_options(c, o);
  EXPECT_EQ(o.planes.sigma_floor, 0.02);
  EXPECT_EQ(o.planes.max_planes, 12);  // the base's own value stays
  EXPECT_EQ(o.init.window, 0.7);
  // Built-in defaults as the base.
  write_variant_config("", v, tmp.path() / "configs/d.yaml");
  EstimatorOptions d;
  load_estimator_options(load_config((tmp.path() / "configs/d.yaml").string()), d);
  EXPECT_EQ(d.planes.sigma_floor, 0.02);
}

TEST(OptionGrid, MisspeltKeyFailsBeforeAnyRun) {
  const test::TempDir tmp;
  Variant v;
  v.values = {{"estimator.planes.sigma_flor", "0.02"}};
  try {
    write_variant_config("", v, tmp.path() / "v.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key 'estimator.planes.sigma_flor'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pgdvio::suite
