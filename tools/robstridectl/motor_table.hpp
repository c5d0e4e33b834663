// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "client_types.hpp"

namespace robstridectl {

// The newest setup_failed event's sentence of each motor, by BUS:ID and by name.
class SetupFailures {
 public:
  void take(const EventView& event);
  // The sentence, or "" when none came.
  [[nodiscard]] std::string of(const MotorView& motor) const;

 private:
  std::map<std::string, std::string> by_motor_;
};

// A motor the daemon has not configured cannot be enabled; its state reads "not configured"
// rather than "disabled", unless it is offline, faulted or e-stopped (which say more).
bool awaiting_setup(const MotorView& motor) noexcept;

// One line per motor of `buses` (of `only`, when not empty), then one line for each motor that is
// not configured: why, as far as `failures` knows it, and what that refuses.
void print_motor_table(const std::vector<BusView>& buses, const std::vector<std::string>& only,
                       const SetupFailures& failures, bool colour, std::ostream& out);

// Colour on a terminal only, and not with NO_COLOR set.
bool colour_wanted();

}  // namespace robstridectl
