// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <iosfwd>
#include <optional>
#include <string>

#include "client_types.hpp"
#include "direct_requester.hpp"

namespace robstridectl {

struct CalibrateOptions {
  std::string motor;
  bool confirm = false;  // without it nothing is sent: the plan is printed
  bool check = false;    // after the boot: read back what the calibration left
  std::string cogging;   // "on" or "off": cogging compensation (alveolous_open), or empty
  bool direct = false;   // --direct: no daemon state to check, so the motor is stopped first for its status
};

// The encoder calibration the RobStride manual describes (iq_test, a boot unloaded), its check,
// and cogging compensation (alveolous_open), guarded like zero: the motor disabled, --confirm.
// `state` is the motor's newest state (nothing: not in the daemon's state).
int run_calibrate(Requester& client, const std::optional<MotorView>& state, const CalibrateOptions& options,
                  std::ostream& out, std::ostream& err);
// The same on a bus no daemon owns: the motor (a CAN id) is stopped first, and its status reply
// (faults, mode, position) stands for the daemon's state.
int run_direct_calibrate(DirectRequester& bus, CalibrateOptions options, std::ostream& out, std::ostream& err);

}  // namespace robstridectl
