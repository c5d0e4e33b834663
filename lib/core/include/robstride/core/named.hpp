// SPDX-License-Identifier: Apache-2.0
// One table per enum, read by everything that names its values (the configuration, the CLI,
// the logs, the DDS check): an entry has at least `.value` and `.name`. The lookups below are
// the only name <-> value code; each enum's header wraps them as NAME_name(value) and
// NAME_named(text).
#pragma once

#include <iterator>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace robstride::core {

template <typename E>
struct Named {
  E value;
  std::string_view name;
};

template <typename Table, typename E>
constexpr std::string_view name_in(const Table& table, E value) noexcept {
  for (const auto& entry : table) {
    if (entry.value == value) {
      return entry.name;
    }
  }
  return "unknown";
}

template <typename Table>
constexpr auto value_in(const Table& table, std::string_view name) noexcept -> std::optional<decltype(table[0].value)> {
  for (const auto& entry : table) {
    if (entry.name == name) {
      return entry.value;
    }
  }
  return std::nullopt;
}

// Every name of the table, in its order: for a command line's choices and an error's "known: …".
template <typename Table>
std::vector<std::string> names_in(const Table& table) {
  std::vector<std::string> names;
  names.reserve(std::size(table));
  for (const auto& entry : table) {
    names.emplace_back(entry.name);
  }
  return names;
}

}  // namespace robstride::core
