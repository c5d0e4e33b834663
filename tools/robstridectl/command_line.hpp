// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "bringup_commands.hpp"
#include "busload_command.hpp"
#include "calibrate_command.hpp"
#include "compat_commands.hpp"
#include "daemon_commands.hpp"
#include "decode_command.hpp"
#include "direct_requester.hpp"
#include "exit_codes.hpp"
#include "security_commands.hpp"
#include "telemetry_commands.hpp"

namespace robstridectl {

// What the chosen subcommand does, set by its own CLI11 callback: exactly one of the three
// functions. A subcommand nobody registered cannot be reached, and none is looked up by name.
struct Action {
  std::string name;  // as typed: "param get"
  // Needs neither DDS nor a bus (decode, param list, security …): runs before --identity loads.
  bool offline = false;
  std::function<int()> run;                     // finds its own way (offline, MotorBridge forms)
  std::function<int(Requester&)> request;       // admin requests: to the daemon or to --direct's bus
  std::function<int(DaemonClient&)> daemon;     // needs the daemon
  std::function<int(DirectRequester&)> direct;  // what a daemon command does with --direct, if it can
};

// Every option of every subcommand, and the action the parse chose.
struct CommandLine {
  DaemonOptions options;
  std::vector<std::string> motors;
  std::vector<std::string> buses;
  FollowOptions follow;
  std::string motor;
  std::string param;
  std::string mode;
  double duration = 0;
  std::string record_format = "csv";  // record: csv or mcap
  std::vector<std::string> topics;    // record --format mcap
  double max_mib = 0;                 // record --format mcap: the file's size limit
  bool release = false;
  bool confirm = false;
  bool store = false;
  bool force = false;
  int new_id = 0;
  std::string protocol;  // set-protocol
  ParamSetOptions set;
  ScanOptions scan;
  MoveOptions move;
  CalibrateOptions calibrate;
  std::string file;
  bool param_list_json = false;
  DirectOptions direct;
  CompatParamOptions compat_param;
  CompatRunOptions compat_run;
  CompatTarget compat_scan;
  std::string keystore;
  std::string identity;
  SecurityInitOptions security_init;
  std::string security_name;
  std::string security_role;
  int security_days = 3650;
  DecodeOptions decode;
  std::vector<std::string> frames;
  std::vector<std::string> decode_models;
  std::vector<std::string> decode_host_ids;
  std::vector<std::string> decode_filters;
  std::vector<int> decode_motors;
  std::vector<int> decode_types;
  std::vector<std::string> interfaces;
  BusloadOptions busload;
  std::vector<std::string> help_words;
  std::string shell;
  Action action;
};

// The whole command line of robstridectl, on `app`; `c` must outlive it.
void define_command_line(CLI::App& app, CommandLine& c);

// Runs what the parse chose; the process exit code (kExit*).
int run_action(CommandLine& c);

}  // namespace robstridectl
