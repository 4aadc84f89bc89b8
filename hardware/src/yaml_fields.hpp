#pragma once
// Reads typed fields of one YAML file, every failure a ConfigError naming the file, the key and the
// value; unknown keys are refused by name, so a typo never silently becomes a default.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "dockplan/hardware/config_error.hpp"

namespace dockplan::hardware::internal {

class YamlFields {
 public:
  explicit YamlFields(std::string origin) : origin_(std::move(origin)) {}

  /// Parses a file; throws ConfigError for a missing file or malformed YAML.
  static YAML::Node load_file(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!std::filesystem::is_regular_file(path) || !in) throw ConfigError(path.string() + ": no such file");
    std::stringstream text;
    text << in.rdbuf();
    try {
      return YAML::Load(text.str());
    } catch (const YAML::Exception& e) {
      throw ConfigError(path.string() + ": malformed YAML: " + e.what());
    }
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw ConfigError(origin_ + ": " + key + ": " + what);
  }
  template <typename T>
  [[noreturn]] void fail_value(const std::string& key, const T& value, const std::string& why) const {
    std::ostringstream message;
    message << key << " = " << value;
    throw ConfigError(origin_ + ": " + message.str() + ": " + why);
  }

  static std::string join(const std::string& prefix, const std::string& key) {
    return prefix.empty() ? key : prefix + "." + key;
  }

  void check_keys(const YAML::Node& map, const std::string& prefix,
                  const std::set<std::string>& known) const {
    if (!map.IsMap()) fail(prefix.empty() ? "<top level>" : prefix, "must be a mapping");
    for (const auto& entry : map) {
      // A key that is a list or a mapping (YAML's `? [a, b]`) names nothing.
      if (!entry.first.IsScalar()) {
        fail(prefix.empty() ? "<top level>" : prefix,
             "the key at line " + std::to_string(entry.first.Mark().line + 1) + " is not a name");
      }
      const std::string key = entry.first.Scalar();
      if (!known.contains(key)) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(join(prefix, key), "unknown key (known: " + list + ")");
      }
    }
  }

  double number(const YAML::Node& node, const std::string& key) const {
    if (!node || !node.IsScalar()) fail(key, "missing or not a number");
    double value = 0.0;
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      fail_value(key, node.Scalar(), "not a number");
    }
    if (!std::isfinite(value)) fail_value(key, node.Scalar(), "must be finite");
    return value;
  }
  double number_or(const YAML::Node& node, const std::string& key, double fallback) const {
    return node ? number(node, key) : fallback;
  }
  /// A number checked against [lo, hi] (either bound may be open: lo_open / hi_open).
  double ranged(const YAML::Node& node, const std::string& key, double fallback, double lo, double hi,
                bool lo_open = false) const {
    const double value = number_or(node, key, fallback);
    if (value < lo || value > hi || (lo_open && value == lo)) {
      std::ostringstream range;
      range << "must be in " << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
      fail_value(key, value, range.str());
    }
    return value;
  }
  bool boolean_or(const YAML::Node& node, const std::string& key, bool fallback) const {
    if (!node) return fallback;
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      fail_value(key, node.IsScalar() ? node.Scalar() : "<non-scalar>", "must be true or false");
    }
  }
  std::string text_or(const YAML::Node& node, const std::string& key, std::string fallback) const {
    if (!node) return fallback;
    if (!node.IsScalar()) fail(key, "must be a string");
    return node.Scalar();
  }
  std::vector<double> numbers(const YAML::Node& node, const std::string& key, std::size_t count) const {
    if (!node || !node.IsSequence() || node.size() != count) {
      fail(key, "must be a list of " + std::to_string(count) + " numbers");
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < count; ++i) out.push_back(number(node[i], key + "[" + std::to_string(i) + "]"));
    return out;
  }
  const std::string& origin() const { return origin_; }

 private:
  std::string origin_;
};

}  // namespace dockplan::hardware::internal
