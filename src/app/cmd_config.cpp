// `pgdvio config`: the configuration `run` would use, every option with its effective value and
// its documentation, as YAML that `--config` reads back. With no file it lists the defaults, so
// it is also the reference of the estimator's options (docs/config.md covers the other sections).
#include <iostream>
#include <memory>
#include <string>

#include "command.hpp"
#include "options_check.hpp"
#include "pgdvio/core/options.hpp"
#include "pgdvio/estimator/estimator_options.hpp"
#include "pgdvio/io/config.hpp"

namespace pgdvio::app {
namespace {

struct ConfigArgs {
  std::string config;
};

int run_config(const ConfigArgs& a) {
  Config config = a.config.empty() ? Config{} : load_config(a.config);
  EstimatorOptions opts;
  load_estimator_options(config, opts);  // rejects unknown estimator keys like `run` does
  check_estimator_options(opts, config);  // and values out of range
  config.estimator = YAML::Node();       // written below with every option resolved
  OptionYamlWriter estimator;
  estimator.section("estimator", opts);
  std::cout << config_to_yaml(config) << estimator.text();
  return 0;
}

}  // namespace

Command make_config_command(CLI::App& parent) {
  auto args = std::make_shared<ConfigArgs>();
  Command c;
  c.app = parent.add_subcommand(
      "config", "Print the effective configuration (defaults, or a file's values) with every option documented");
  c.app->add_option("--config", args->config, "YAML config (docs/config.md) to resolve; omit for the defaults")
      ->check(CLI::ExistingFile);
  c.run = [args] { return run_config(*args); };
  return c;
}

}  // namespace pgdvio::app
