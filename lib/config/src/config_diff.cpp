// SPDX-License-Identifier: Apache-2.0
#include "robstride/config/config_diff.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <map>
#include <set>

#include "robstride/config/yaml_reader.hpp"

namespace robstride::config {

namespace {

std::string item_key(const YAML::Node& item, std::size_t index) {
  if (item.IsMap() && item["name"] && item["name"].IsScalar()) {
    return item["name"].Scalar();
  }
  return std::to_string(index);
}

std::map<std::string, YAML::Node> items_by_key(const YAML::Node& sequence) {
  std::map<std::string, YAML::Node> items;
  for (std::size_t i = 0; i < sequence.size(); ++i) {
    items.emplace(item_key(sequence[i], i), sequence[i]);
  }
  return items;
}

void diff(const YAML::Node& a, const YAML::Node& b, const std::string& path, std::vector<std::string>& out) {
  const bool a_set = a.IsDefined() && !a.IsNull();
  const bool b_set = b.IsDefined() && !b.IsNull();
  if (!a_set || !b_set || a.Type() != b.Type()) {
    if (a_set || b_set) {
      out.push_back(path);
    }
    return;
  }
  if (a.IsScalar()) {
    if (a.Scalar() != b.Scalar()) {
      out.push_back(path);
    }
    return;
  }
  if (a.IsMap()) {
    std::set<std::string> keys;
    for (const auto& kv : a) {
      keys.insert(kv.first.Scalar());
    }
    for (const auto& kv : b) {
      keys.insert(kv.first.Scalar());
    }
    for (const auto& key : keys) {
      diff(a[key], b[key], path.empty() ? key : fmt::format("{}.{}", path, key), out);
    }
    return;
  }
  const auto items_a = items_by_key(a);
  const auto items_b = items_by_key(b);
  std::set<std::string> keys;
  for (const auto& [key, node] : items_a) {
    keys.insert(key);
  }
  for (const auto& [key, node] : items_b) {
    keys.insert(key);
  }
  for (const auto& key : keys) {
    const auto in_a = items_a.find(key);
    const auto in_b = items_b.find(key);
    diff(in_a != items_a.end() ? in_a->second : YAML::Node(), in_b != items_b.end() ? in_b->second : YAML::Node(),
         fmt::format("{}[{}]", path, key), out);
  }
}

}  // namespace

std::vector<std::string> changed_keys(const std::string& before, const std::string& after) {
  std::vector<std::string> out;
  diff(parse_yaml(before, "before"), parse_yaml(after, "after"), "", out);
  return out;
}

}  // namespace robstride::config
