// SPDX-License-Identifier: Apache-2.0
#include "robstride/protocol/models.hpp"

#include <algorithm>
#include <cctype>

namespace robstride::protocol {

namespace {

// Manuals give ±12.57 rad (±4π rounded) as P_MAX on current firmware.
constexpr float kPositionMax = 12.57F;

struct ModelRow {
  Model model;
  std::string_view name;
  Ranges ranges;
};

// RS02 and RS05 current ranges are the manuals' (copied from RS00, ±16 A):
// lower than the probable hardware limit, which errs on the safe side.
// EL05 torque: ±6 N·m from the manual text (the English C sample says 5.5).
constexpr std::array<ModelRow, 9> kModels{{
    {Model::rs00, "rs-00", {kPositionMax, 33.0F, 14.0F, 500.0F, 5.0F, 16.0F}},
    {Model::rs01, "rs-01", {kPositionMax, 44.0F, 17.0F, 500.0F, 5.0F, 23.0F}},
    {Model::rs02, "rs-02", {kPositionMax, 44.0F, 17.0F, 500.0F, 5.0F, 16.0F}},
    {Model::rs03, "rs-03", {kPositionMax, 20.0F, 60.0F, 5000.0F, 100.0F, 43.0F}},
    {Model::rs04, "rs-04", {kPositionMax, 15.0F, 120.0F, 5000.0F, 100.0F, 90.0F}},
    {Model::rs05, "rs-05", {kPositionMax, 50.0F, 5.5F, 500.0F, 5.0F, 16.0F}},
    {Model::rs06, "rs-06", {kPositionMax, 50.0F, 36.0F, 5000.0F, 100.0F, 57.0F}},
    {Model::el05, "el-05", {kPositionMax, 50.0F, 6.0F, 500.0F, 5.0F, 11.0F}},
    {Model::cybergear, "cybergear", {kPositionMax, 30.0F, 12.0F, 500.0F, 5.0F, 23.0F}},
}};

// Per model, the largest value of each range across the manuals and the tables other drivers ship
// (reference §A6.2); LR's RS06 position range of 112.5 rad is a typo and is left out.
constexpr std::array<ModelRow, 9> kWidestDocumented{{
    {Model::rs00, "rs-00", {kPositionMax, 50.0F, 17.0F, 500.0F, 5.0F, 16.0F}},
    {Model::rs01, "rs-01", {kPositionMax, 44.0F, 17.0F, 500.0F, 5.0F, 23.0F}},
    {Model::rs02, "rs-02", {kPositionMax, 44.0F, 20.0F, 500.0F, 5.0F, 16.0F}},
    {Model::rs03, "rs-03", {kPositionMax, 50.0F, 60.0F, 5000.0F, 100.0F, 43.0F}},
    {Model::rs04, "rs-04", {15.0F, 33.0F, 120.0F, 5000.0F, 100.0F, 90.0F}},
    {Model::rs05, "rs-05", {kPositionMax, 50.0F, 17.0F, 500.0F, 5.0F, 16.0F}},
    {Model::rs06, "rs-06", {kPositionMax, 50.0F, 60.0F, 5000.0F, 100.0F, 57.0F}},
    {Model::el05, "el-05", {kPositionMax, 50.0F, 6.0F, 500.0F, 5.0F, 11.0F}},
    {Model::cybergear, "cybergear", {kPositionMax, 30.0F, 12.0F, 500.0F, 5.0F, 27.0F}},
}};

const ModelRow& row(Model model) noexcept {
  const auto* found =
      std::find_if(kModels.begin(), kModels.end(), [model](const ModelRow& r) { return r.model == model; });
  return found == kModels.end() ? kModels.front() : *found;
}

struct Alias {
  std::string_view spelling;
  Model model;
};

// Spellings other tools use (compared like the canonical names).
constexpr std::array<Alias, 4> kAliases{{
    {"rs05el", Model::el05},
    {"edulite05", Model::el05},
    {"xiaomicybergear", Model::cybergear},
    {"cybergearmicromotor", Model::cybergear},
}};

bool is_separator(char c) noexcept { return c == '-' || c == '_' || c == ' '; }

char lower(char c) noexcept { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

// Case-insensitive comparison that ignores '-', '_' and ' ' on both sides.
bool same_name(std::string_view a, std::string_view b) noexcept {
  std::size_t i = 0;
  std::size_t j = 0;
  while (true) {
    while (i < a.size() && is_separator(a[i])) {
      ++i;
    }
    while (j < b.size() && is_separator(b[j])) {
      ++j;
    }
    if (i == a.size() || j == b.size()) {
      return i == a.size() && j == b.size();
    }
    if (lower(a[i]) != lower(b[j])) {
      return false;
    }
    ++i;
    ++j;
  }
}

}  // namespace

Ranges manual_ranges(Model model) noexcept { return row(model).ranges; }

Ranges widest_documented_ranges(Model model) noexcept {
  const auto* found = std::find_if(kWidestDocumented.begin(), kWidestDocumented.end(),
                                   [model](const ModelRow& r) { return r.model == model; });
  return found == kWidestDocumented.end() ? manual_ranges(model) : found->ranges;
}

ModelSpec model_spec(Model model) noexcept { return ModelSpec{model, manual_ranges(model)}; }

std::string_view model_name(Model model) noexcept { return row(model).name; }

std::optional<Model> model_named(std::string_view name) noexcept {
  for (const ModelRow& r : kModels) {
    if (same_name(r.name, name)) {
      return r.model;
    }
  }
  for (const Alias& alias : kAliases) {
    if (same_name(alias.spelling, name)) {
      return alias.model;
    }
  }
  return std::nullopt;
}

std::string_view model_name_list() noexcept {
  return "rs-00, rs-01, rs-02, rs-03, rs-04, rs-05, rs-06, el-05, cybergear";
}

}  // namespace robstride::protocol
