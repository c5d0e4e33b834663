// SPDX-License-Identifier: Apache-2.0
#include "robstride/config/yaml_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace robstride::config {

std::string child_path(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : fmt::format("{}.{}", path, key);
}

void YamlReader::fail(const YAML::Node& node, const std::string& path, const std::string& what) const {
  const YAML::Mark mark = node.Mark();
  throw ConfigError(fmt::format("{}:{}:{}: {}: {}", source_, mark.line + 1, mark.column + 1,
                                path.empty() ? std::string("(top level)") : path, what));
}

std::string YamlReader::key_text(const YAML::Node& key, const std::string& path) const {
  if (!key.IsScalar()) {
    fail(key, path, "a key must be a plain word, not a list or a mapping (is a '?' or a bracket out of place?)");
  }
  return key.Scalar();
}

void YamlReader::only_keys(const YAML::Node& map, const std::string& path,
                           std::initializer_list<std::string_view> keys) const {
  if (!map.IsMap()) {
    fail(map, path, "expected a mapping of keys to values");
  }
  std::vector<std::string> seen;
  for (const auto& entry : map) {
    const auto key = key_text(entry.first, path);
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
      fail(entry.first, child_path(path, key), "the key appears twice; keep one");
    }
    seen.push_back(key);
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      std::string known;
      for (const auto k : keys) {
        known += known.empty() ? "" : ", ";
        known += k;
      }
      fail(entry.first, child_path(path, key), fmt::format("unknown key (known keys: {})", known));
    }
  }
}

double YamlReader::number(const YAML::Node& map, const char* key, const std::string& path, double fallback) const {
  const YAML::Node n = map[key];
  return n ? value<double>(n, child_path(path, key), "a number") : fallback;
}

int YamlReader::integer(const YAML::Node& map, const char* key, const std::string& path, int fallback) const {
  const YAML::Node n = map[key];
  return n ? value<int>(n, child_path(path, key), "a whole number") : fallback;
}

bool YamlReader::flag(const YAML::Node& map, const char* key, const std::string& path, bool fallback) const {
  const YAML::Node n = map[key];
  return n ? value<bool>(n, child_path(path, key), "true or false") : fallback;
}

std::string YamlReader::text(const YAML::Node& map, const char* key, const std::string& path,
                             std::string fallback) const {
  const YAML::Node n = map[key];
  return n ? value<std::string>(n, child_path(path, key), "a string") : std::move(fallback);
}

double YamlReader::probability(const YAML::Node& map, const char* key, const std::string& path) const {
  const double p = number(map, key, path, 0.0);
  if (p < 0.0 || p > 1.0) {
    fail(map[key], child_path(path, key), fmt::format("a probability must be from 0 to 1, got {}", p));
  }
  return p;
}

YAML::Node parse_yaml(const std::string& text, const std::string& source) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw ConfigError(fmt::format("{}: the file is empty; it must hold a YAML mapping (config/ has examples)", source));
  }
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(fmt::format("{}:{}:{}: not valid YAML: {}", source, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
}

std::string read_text_file(const std::string& path, const char* what) {
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) {
    throw ConfigError(fmt::format("cannot read {} '{}': it is a directory; give the YAML file in it", what, path));
  }
  std::ifstream in(path);
  if (!in) {
    throw ConfigError(fmt::format("cannot read {} '{}': check the path and its permissions", what, path));
  }
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace robstride::config
