// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <string>

#include "robstride/core/setpoint.hpp"

namespace robstridectl {

// The control modes as help and errors list them, from core's table: "mit, position, …, damp or hold".
inline std::string control_mode_choices() {
  const auto names = robstride::core::names_in(robstride::core::kControlModes);
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    out += i == 0 ? "" : (i + 1 == names.size() ? " or " : ", ");
    out += names[i];
  }
  return out;
}

}  // namespace robstridectl
