// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <iosfwd>
#include <string>

#include "daemon_commands.hpp"

namespace robstridectl {

// MotorBridge's command forms (motorbridge-cli), so that notes written for it work here.
// Each goes through the daemon when one owns --channel, and straight on the bus otherwise.
struct CompatTarget {
  std::string vendor = "robstride";
  std::string channel = "can0";
  std::string model = "rs-00";
  bool model_given = false;  // --model was on the command line (the daemon then checks it against its own)
  int motor_id = 1;
  std::string feedback_id = "0xFD";  // MotorBridge's name for the host id
  int reply_timeout_ms = 100;
};

struct CompatParamOptions {
  CompatTarget target;
  std::string param_id;  // 0xINDEX or a name
  std::string type;      // must agree with the table
  double value = 0;
  int verify = 0;
  int store = 0;
};

struct CompatRunOptions {
  CompatTarget target;
  std::string mode;  // enable, disable, set-zero, save, pos-vel, mit, vel
  int zero_exp = 0;
  int store = 0;
  double pos = 0, vlim = 1.0, loc_kp = 0, vel = 0, kp = 0, kd = 0, tau = 0;
  bool loc_kp_given = false;
  int loop = 1;
  int dt_ms = 100;
};

int run_compat_read_param(const CompatParamOptions& options, const DaemonOptions& daemon, std::ostream& out,
                          std::ostream& err);
int run_compat_write_param(const CompatParamOptions& options, const DaemonOptions& daemon, std::ostream& out,
                           std::ostream& err);
int run_compat_scan(const CompatTarget& target, const ScanOptions& scan, const DaemonOptions& daemon, std::ostream& out,
                    std::ostream& err);
int run_compat_run(const CompatRunOptions& options, const DaemonOptions& daemon, std::ostream& out, std::ostream& err);

}  // namespace robstridectl
