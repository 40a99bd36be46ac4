#include "options_check.hpp"

#include "pgdvio/core/error.hpp"
#include "pgdvio/estimator/options_check.hpp"
#include "pgdvio/io/options_yaml.hpp"

namespace pgdvio::app {
namespace {

/// Names an option in messages with the config file's line of its key, where it was written.
class Complaint {
 public:
  explicit Complaint(const Config& config) : config_(config) {}

  /// `path` is below `estimator.`, e.g. "tracker.klt_window".
  [[noreturn]] void operator()(const std::string& path, const std::string& reason) const {
    throw InputError(config_.file.empty() ? "<config>" : config_.file, line_of(path),
                     "estimator." + path + ": " + reason);
  }

 private:
  long line_of(const std::string& path) const {
    if (!config_.estimator || !config_.estimator.IsMap()) return 0;
    YAML::Node node;
    node.reset(config_.estimator);  // reset, not =: assigning a Node would write into the config
    std::size_t from = 0;
    for (;;) {
      const std::size_t dot = path.find('.', from);
      const std::string key = path.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
      if (!node.IsMap() || !node[key]) return 0;
      node.reset(node[key]);
      if (dot == std::string::npos) return yaml_line(node);
      from = dot + 1;
    }
  }

  const Config& config_;
};

}  // namespace

void check_estimator_options(const EstimatorOptions& opts, const Config& config) {
  const Complaint complaint(config);
  pgdvio::check_estimator_options(opts, [&](const std::string& path, const std::string& reason) {
    complaint(path, reason);
  });
}

}  // namespace pgdvio::app
