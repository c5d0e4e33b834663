// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "client_types.hpp"

namespace robstridectl {

struct MoveOptions {
  std::string motor;
  std::string mode = "mit";  // mit, position, velocity, current, damp, hold
  double position = 0, velocity = 0, kp = 0, kd = 0, torque = 0, current = 0;
  double velocity_limit = 0, current_limit = 0, acceleration = 0;
  double duration_s = 1.0;
  double rate_hz = 100.0;
};

// Enables MOTOR, streams one setpoint for the duration, then disables it.
int run_move(DaemonClient& client, const MoveOptions& options, std::ostream& out, std::ostream& err);
// State samples of MOTORs (all when empty) as CSV for the duration.
int run_record(DaemonClient& client, const std::vector<std::string>& motors, const std::string& file, double duration_s,
               std::ostream& out, std::ostream& err);
// Every writable parameter of MOTOR (that the daemon does not own) to YAML: a backup, with the
// motor's name, BUS:ID, model and firmware and the date. Each read that times out is asked again,
// up to three times; what still gets no answer is left out, listed under not_read, and the exit
// code is then 1.
int run_param_dump(Requester& client, const std::string& motor, const std::string& file, std::ostream& out,
                   std::ostream& err);
// Writes (and reads back) every parameter of a dump file; --store saves to flash at the end. A dump
// of another model is refused unless `force`; one of another motor is said.
int run_param_load(Requester& client, const std::string& motor, const std::string& file, bool store, bool force,
                   std::ostream& out, std::ostream& err);

}  // namespace robstridectl
