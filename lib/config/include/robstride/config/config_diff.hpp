// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

namespace robstride::config {

// The keys whose values differ between two YAML texts, as paths such as
// "buses[left_leg].motors[hip_pitch].limits.velocity": list items with a `name` are
// named by it (so reordering them changes nothing), the others by their index.
// A key present on one side only counts as changed. Both texts must parse.
std::vector<std::string> changed_keys(const std::string& before, const std::string& after);

}  // namespace robstride::config
