#include "pgdvio/suite/option_grid.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

#include "pgdvio/core/error.hpp"
#include "pgdvio/estimator/estimator_options.hpp"
#include "pgdvio/io/config.hpp"

namespace pgdvio::suite {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  return parts;
}

/// Sets root[a][b]...[z] = value, creating the mappings on the way. yaml-cpp nodes are handles
/// into the tree: the child handle from operator[] writes through to its parent.
void set_dotted(YAML::Node node, const std::vector<std::string>& parts, std::size_t i, const std::string& value,
                const std::string& key) {
  if (i + 1 == parts.size()) {
    node[parts[i]] = YAML::Load(value);
    return;
  }
  YAML::Node child = node[parts[i]];
  if (child.IsNull() || !child.IsDefined()) child = YAML::Node(YAML::NodeType::Map);
  if (!child.IsMap()) throw InputError("options." + key + ": '" + parts[i] + "' is not a section");
  set_dotted(child, parts, i + 1, value, key);
}

}  // namespace

std::string Variant::label() const {
  std::string out;
  for (const auto& [key, value] : values) {
    const std::string leaf = key.substr(key.rfind('.') + 1);
    out += (out.empty() ? "" : ", ") + leaf + "=" + value;
  }
  return out;
}

std::vector<Variant> expand_grid(const std::vector<GridAxis>& grid) {
  std::vector<Variant> variants(1);
  for (const GridAxis& axis : grid) {
    std::vector<Variant> next;
    for (const Variant& v : variants)
      for (const YAML::Node& value : axis.values) {
        Variant w = v;
        w.values.emplace_back(axis.key, value.Scalar());
        next.push_back(std::move(w));
      }
    variants = std::move(next);
  }
  return variants;
}

std::string write_variant_config(const std::string& base, const Variant& variant, const fs::path& out) {
  YAML::Node root = base.empty() ? YAML::Node(YAML::NodeType::Map) : YAML::Clone(load_yaml_file(base));
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!base.empty() && root["sensors"] && root["sensors"]["calibration"]) {
    const fs::path cal = root["sensors"]["calibration"].as<std::string>();
    if (cal.is_relative()) root["sensors"]["calibration"] = (fs::path(base).parent_path() / cal).lexically_normal().string();
  }
  for (const auto& [key, value] : variant.values) set_dotted(root, split_key(key), 0, value, key);
  YAML::Emitter emit;
  emit << root;
  std::string text = "# pgdvio bench: " + (base.empty() ? std::string("built-in defaults") : base);
  text += variant.values.empty() ? "\n" : " with " + variant.label() + "\n";
  text += std::string(emit.c_str()) + "\n";
  fs::create_directories(out.parent_path());
  std::ofstream(out) << text;
  const Config config = load_config(out.string());
  EstimatorOptions opts;
  load_estimator_options(config, opts);
  return text;
}

}  // namespace pgdvio::suite
