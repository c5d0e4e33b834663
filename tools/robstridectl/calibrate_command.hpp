// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <iosfwd>
#include <optional>
#include <string>

#include "client_types.hpp"

namespace robstridectl {

struct CalibrateOptions {
  std::string motor;
  bool confirm = false;  // without it nothing is sent: the plan is printed
  bool check = false;    // after the boot: read back what the calibration left
  std::string cogging;   // "on" or "off": cogging compensation (alveolous_open), or empty
};

// The encoder calibration the RobStride manual describes (iq_test, a boot unloaded), its check,
// and cogging compensation (alveolous_open), guarded like zero: the motor disabled, --confirm.
// `state` is the motor's newest state (nothing: not in the daemon's state).
int run_calibrate(Requester& client, const std::optional<MotorView>& state, const CalibrateOptions& options,
                  std::ostream& out, std::ostream& err);

}  // namespace robstridectl
