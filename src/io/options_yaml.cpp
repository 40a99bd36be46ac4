#include "pgdvio/io/options_yaml.hpp"

#include <filesystem>

#include "pgdvio/core/error.hpp"

namespace pgdvio {
namespace {

std::string describe(const YAML::Node& value) {
  if (value.IsScalar()) return "'" + value.Scalar() + "'";
  if (value.IsSequence()) return "a list";
  if (value.IsMap()) return "a mapping";
  return "nothing";
}

[[noreturn]] void bad_value(const YAML::Node& value, const std::string& file,
                            const std::string& key_path, const char* expected) {
  throw InputError(file, yaml_line(value),
                   key_path + ": expected " + expected + ", got " + describe(value));
}

template <class T>
T convert_scalar(const YAML::Node& value, const std::string& file, const std::string& key_path,
                 const char* expected) {
  if (!value.IsScalar()) bad_value(value, file, key_path, expected);
  try {
    return value.as<T>();
  } catch (const YAML::Exception&) {
    bad_value(value, file, key_path, expected);
  }
}

}  // namespace

long yaml_line(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? 0 : mark.line + 1;
}

void read_option_value(const YAML::Node& value, bool& out, const std::string& file,
                       const std::string& key_path) {
  out = convert_scalar<bool>(value, file, key_path, "true or false");
}

void read_option_value(const YAML::Node& value, int& out, const std::string& file,
                       const std::string& key_path) {
  out = convert_scalar<int>(value, file, key_path, "an integer");
}

void read_option_value(const YAML::Node& value, double& out, const std::string& file,
                       const std::string& key_path) {
  out = convert_scalar<double>(value, file, key_path, "a number");
}

void read_option_value(const YAML::Node& value, std::string& out, const std::string& file,
                       const std::string& key_path) {
  out = convert_scalar<std::string>(value, file, key_path, "a string");
}

void read_option_value(const YAML::Node& value, std::vector<double>& out,
                       const std::string& file, const std::string& key_path) {
  if (!value.IsSequence()) bad_value(value, file, key_path, "a list of numbers");
  std::vector<double> parsed;
  for (const YAML::Node& item : value) {
    parsed.push_back(convert_scalar<double>(item, file, key_path, "a list of numbers"));
  }
  out = std::move(parsed);
}

void require_yaml_map(const YAML::Node& node, const std::string& file,
                      const std::string& key_path) {
  if (!node || node.IsNull() || node.IsMap()) return;
  const std::string where = key_path.empty() ? "top level" : key_path.substr(0, key_path.size() - 1);
  throw InputError(file, yaml_line(node), where + ": expected a mapping of keys, got " +
                                              describe(node));
}

void reject_unknown_keys(const YAML::Node& map, const std::set<std::string>& known,
                         const std::string& file, const std::string& prefix) {
  std::set<std::string> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
    if (!seen.insert(key).second) {  // YAML parsers keep one of the two silently
      throw InputError(file, yaml_line(it->first), "duplicate key '" + prefix + key + "'");
    }
    if (known.count(key)) continue;
    std::string expected;
    for (const std::string& k : known) expected += (expected.empty() ? "" : ", ") + k;
    throw InputError(file, yaml_line(it->first),
                     "unknown key '" + prefix + key + "' (known here: " + expected + ")");
  }
}

YAML::Node load_yaml_file(const std::string& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw InputError(file, 0, "no such file");
  try {
    return YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.is_null() ? 0 : e.mark.line + 1, "YAML syntax: " + e.msg);
  }
}

}  // namespace pgdvio
