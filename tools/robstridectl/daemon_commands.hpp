// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "client_types.hpp"
#include "exit_codes.hpp"

namespace robstridectl {

// Options every command that talks to the daemon shares.
struct DaemonOptions {
  int domain = 0;
  std::string prefix = "rt/robstride/";
  double timeout_s = 5.0;
  bool json = false;
  std::optional<robstride::security::Identity> identity;  // --identity, checked
};

struct ParamSetOptions {
  std::string motor;
  std::string param;  // name or 0xINDEX
  double value = 0;
  std::string type;  // optional; must agree with the table
  bool verify = false;
  bool store = false;
};

struct ScanOptions {
  std::string bus;
  int first = 1;
  int last = 127;
  std::vector<std::string> host_ids;
  std::string protocol = "both";  // both, private or mit
};

// Prints the reply's sentence (on `err` when it is a no, or no reply came); the exit code for it.
int report(const std::optional<ReplyView>& reply, Requester& client, std::ostream& out, std::ostream& err);

// Says on `err` which of `wanted` (names or BUS:ID) no bus of the daemon has; false if any.
bool check_known(const std::vector<BusView>& buses, const std::vector<std::string>& wanted, std::ostream& err);

// Each returns the process exit code (kExit*); output to `out`, problems to `err`.
int run_list(DaemonClient& client, const DaemonOptions& options, std::ostream& out, std::ostream& err);
int run_status(DaemonClient& client, const DaemonOptions& options, const std::vector<std::string>& motors,
               std::ostream& out, std::ostream& err);
int run_watch(DaemonClient& client, const DaemonOptions& options, const std::vector<std::string>& motors,
              double duration_s, std::ostream& out, std::ostream& err);
// enable, disable, stop (= disable: type 4), clear-fault, save, version: one request per motor.
int run_motor_op(Requester& client, const DaemonOptions& options, const std::string& op,
                 const std::vector<std::string>& motors, std::ostream& out, std::ostream& err);
int run_estop(DaemonClient& client, bool release, std::ostream& out, std::ostream& err);
// Switches the motor's run mode (stop, write run_mode, read it back; enable again when it ran).
int run_set_mode(Requester& client, const std::string& motor, const std::string& mode_name, std::ostream& out,
                 std::ostream& err);
int run_param_get(Requester& client, const DaemonOptions& options, const std::string& motor, const std::string& param,
                  std::ostream& out, std::ostream& err);
int run_param_set(Requester& client, const ParamSetOptions& options, std::ostream& out, std::ostream& err);
int run_zero(Requester& client, const std::string& motor, bool confirm, bool store, std::ostream& out,
             std::ostream& err);
int run_set_protocol(Requester& client, const std::string& motor, const std::string& protocol, bool confirm,
                     std::ostream& out, std::ostream& err);
int run_set_id(Requester& client, const std::string& motor, int new_id, bool confirm, std::ostream& out,
               std::ostream& err);
int run_scan(Requester& client, const DaemonOptions& options, const ScanOptions& scan, std::ostream& out,
             std::ostream& err);

// The parameter table (no daemon needed).
// The 0x70xx table with the ranges of `model` (rs-00 … cybergear); exit 2 for an unknown model.
int run_param_list(bool json, const std::string& model, std::ostream& out, std::ostream& err);

}  // namespace robstridectl
