#pragma once
// Options structs describe their fields through a member `template <class V> void visit(V& v)`:
//   v("name", field, "doc with units")  for each scalar field,
//   v.section("name", sub_options)      for each nested options struct.
// Loaders (src/io's YAML binding), printers and documentation generators are visitors. This header
// holds the visitor contract and the small visitors that need no file format.
#include <charconv>
#include <cmath>
#include <concepts>
#include <string>
#include <type_traits>
#include <vector>

namespace pgdvio {

/// The field types an options struct may expose to a visitor.
template <class T>
concept OptionScalar = std::same_as<T, bool> || std::same_as<T, int> || std::same_as<T, double> ||
                       std::same_as<T, std::string> || std::same_as<T, std::vector<double>>;

/// One field as seen by OptionLister.
struct OptionField {
  std::string path;           ///< dotted key path, e.g. "sensors.camera.fx"
  std::string type;           ///< "bool", "int", "double", "string" or "list"
  std::string value;          ///< current value as YAML text
  std::string doc;            ///< the field's documentation string
};

/// YAML text of a scalar option value (round-trips through the YAML loader).
inline std::string option_value_text(bool v) { return v ? "true" : "false"; }
inline std::string option_value_text(int v) { return std::to_string(v); }
inline std::string option_value_text(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[40];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back exactly
  std::string out(buf, res.ptr);
  if (out.find_first_of(".eE") == std::string::npos) out += ".0";  // stays a double in YAML
  return out;
}
inline std::string option_value_text(const std::string& v) {
  std::string out = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}
inline std::string option_value_text(const std::vector<double>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + option_value_text(v[i]);
  return out + "]";
}

inline const char* option_type_name(const bool*) { return "bool"; }
inline const char* option_type_name(const int*) { return "int"; }
inline const char* option_type_name(const double*) { return "double"; }
inline const char* option_type_name(const std::string*) { return "string"; }
inline const char* option_type_name(const std::vector<double>*) { return "list"; }

/// Flattens an options struct into its fields, in declaration order (for docs, `--help`,
/// writing the effective configuration next to a run's output).
class OptionLister {
 public:
  explicit OptionLister(std::string prefix = "") : prefix_(std::move(prefix)) {}

  template <OptionScalar T>
  void operator()(const char* name, T& field, const char* doc) {
    fields_.push_back({prefix_ + name, option_type_name(&field), option_value_text(field), doc});
  }
  template <class S>
  void section(const char* name, S& sub) {
    const std::string saved = prefix_;
    prefix_ += std::string(name) + ".";
    sub.visit(*this);
    prefix_ = saved;
  }
  const std::vector<OptionField>& fields() const { return fields_; }

 private:
  std::string prefix_;
  std::vector<OptionField> fields_;
};

/// An options struct: something with a visit() that an OptionLister can walk.
template <class T>
concept VisitableOptions = requires(T& t, OptionLister& v) { t.visit(v); };

/// All fields of `opts` (a copy is visited, so const objects can be listed).
template <VisitableOptions T>
std::vector<OptionField> list_options(const T& opts, const std::string& prefix = "") {
  T copy = opts;
  OptionLister lister(prefix);
  copy.visit(lister);
  return lister.fields();
}

/// Writes options as indented YAML with each field's doc as a trailing comment; the output
/// loads back into the same values.
class OptionYamlWriter {
 public:
  template <OptionScalar T>
  void operator()(const char* name, T& field, const char* doc) {
    out_ += indent() + name + ": " + option_value_text(field) + "  # " + doc + "\n";
  }
  template <class S>
  void section(const char* name, S& sub) {
    out_ += indent() + name + ":\n";
    ++depth_;
    sub.visit(*this);
    --depth_;
  }
  const std::string& text() const { return out_; }

 private:
  std::string indent() const { return std::string(2 * depth_, ' '); }
  int depth_ = 0;
  std::string out_;
};

}  // namespace pgdvio
