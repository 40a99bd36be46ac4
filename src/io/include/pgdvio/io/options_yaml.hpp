#pragma once
// Binds a YAML mapping to an options struct through its visit() (pgdvio/core/options.hpp).
// Keys absent from the YAML keep the struct's defaults; a key the struct does not declare, or a
// value of the wrong type, is an InputError naming the dotted key path and FILE:LINE.
#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include "pgdvio/core/options.hpp"

namespace pgdvio {

/// Scalar conversions, each throwing InputError("file", line, "key.path: ...") on a bad value.
void read_option_value(const YAML::Node& value, bool& out, const std::string& file,
                       const std::string& key_path);
void read_option_value(const YAML::Node& value, int& out, const std::string& file,
                       const std::string& key_path);
void read_option_value(const YAML::Node& value, double& out, const std::string& file,
                       const std::string& key_path);
void read_option_value(const YAML::Node& value, std::string& out, const std::string& file,
                       const std::string& key_path);
void read_option_value(const YAML::Node& value, std::vector<double>& out,
                       const std::string& file, const std::string& key_path);

/// 1-based line of a node in its file (0 when the node has no position, e.g. built in code).
long yaml_line(const YAML::Node& node);

/// Throws unless `node` is a mapping (or null/absent, which means "all defaults").
void require_yaml_map(const YAML::Node& node, const std::string& file, const std::string& key_path);

/// Throws for the first key of `map` that is not in `known`, naming it with its prefix and line.
void reject_unknown_keys(const YAML::Node& map, const std::set<std::string>& known,
                         const std::string& file, const std::string& prefix);

/// The visitor that does the binding. `prefix` is the dotted path of `node` ("" at the top,
/// "estimator." for the estimator section) so messages name the full key.
class YamlOptionLoader {
 public:
  YamlOptionLoader(YAML::Node node, std::string file, std::string prefix)
      : node_(std::move(node)), file_(std::move(file)), prefix_(std::move(prefix)) {
    require_yaml_map(node_, file_, prefix_);
  }

  template <OptionScalar T>
  void operator()(const char* name, T& field, const char* /*doc*/) {
    known_.insert(name);
    if (!node_.IsMap()) return;
    const YAML::Node value = node_[name];
    if (value) read_option_value(value, field, file_, prefix_ + name);
  }

  template <class S>
  void section(const char* name, S& sub) {
    known_.insert(name);
    YamlOptionLoader inner(node_.IsMap() ? node_[name] : YAML::Node(), file_,
                           prefix_ + name + ".");
    sub.visit(inner);
    inner.finish();
  }

  /// Declares a key handled outside visit() (e.g. a raw sub-tree kept for later binding).
  void allow(const std::string& name) { known_.insert(name); }

  /// Rejects keys no visited field claimed. Call after visit().
  void finish() const {
    if (node_.IsMap()) reject_unknown_keys(node_, known_, file_, prefix_);
  }

 private:
  YAML::Node node_;
  std::string file_;
  std::string prefix_;
  std::set<std::string> known_;
};

/// Loads `opts` from a YAML mapping. `file` names the source for messages; `prefix` is the dotted
/// key path of `node` inside that file (e.g. "estimator"), "" for a whole file.
template <class Options>
void load_options(const YAML::Node& node, Options& opts, const std::string& file,
                  const std::string& prefix = "") {
  YamlOptionLoader loader(node, file, prefix.empty() ? prefix : prefix + ".");
  opts.visit(loader);
  loader.finish();
}

/// Parses a YAML file, turning a missing file or a syntax error into InputError with the line.
YAML::Node load_yaml_file(const std::string& file);

}  // namespace pgdvio
