// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

namespace robstride::config {

// A configuration mistake, located: "robstrided.yaml:12:5: buses[0].motors[1].modle: unknown key (…)".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "a.b" from "a" and "b"; "b" at the top level.
std::string child_path(const std::string& path, std::string_view key);

// Reads YAML strictly: every mistake is a ConfigError naming the source,
// line, column and key path, and saying what was expected. Unknown keys are
// errors: a typo must never be ignored.
class YamlReader {
 public:
  explicit YamlReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& path, const std::string& what) const;
  void only_keys(const YAML::Node& map, const std::string& path, std::initializer_list<std::string_view> keys) const;
  // The text of a mapping key under `path`; a list or mapping used as a key fails.
  [[nodiscard]] std::string key_text(const YAML::Node& key, const std::string& path) const;

  // A number that is NaN or infinite is refused as such: no key takes one.
  template <typename T>
  T value(const YAML::Node& node, const std::string& path, const char* expected) const {
    T result{};
    try {
      result = node.as<T>();
    } catch (const YAML::Exception&) {
      fail(node, path, std::string("expected ") + expected + ", got '" + node.Scalar() + "'");
    }
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(result)) {
        fail(node, path, std::string("'") + node.Scalar() + "' is not a finite number; expected " + expected);
      }
    }
    return result;
  }

  double number(const YAML::Node& map, const char* key, const std::string& path, double fallback) const;
  int integer(const YAML::Node& map, const char* key, const std::string& path, int fallback) const;
  bool flag(const YAML::Node& map, const char* key, const std::string& path, bool fallback) const;
  std::string text(const YAML::Node& map, const char* key, const std::string& path, std::string fallback) const;
  double probability(const YAML::Node& map, const char* key, const std::string& path) const;

  // One of the names of `table` (an enum's table, core/named.hpp), or a failure listing them.
  template <typename Table>
  auto choice(const YAML::Node& node, const std::string& path, const char* what, const Table& table) const {
    const auto name = value<std::string>(node, path, what);
    std::string known;
    for (const auto& entry : table) {
      if (name == entry.name) {
        return entry.value;
      }
      known += known.empty() ? "" : ", ";
      known += entry.name;
    }
    fail(node, path, "unknown " + std::string(what) + " '" + name + "' (known: " + known + ")");
  }

  [[nodiscard]] const std::string& source() const noexcept { return source_; }

 private:
  std::string source_;
};

// Parses `text` (named `source` in messages), or reads and parses a file.
YAML::Node parse_yaml(const std::string& text, const std::string& source);
std::string read_text_file(const std::string& path, const char* what);

}  // namespace robstride::config
