// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "robstride/client/requester.hpp"
#include "robstride/protocol/parameters.hpp"

// A backup holds a motor's tuning and zero frame, with its name, BUS:ID, model, firmware and the
// date. The daemon sets the rest itself (its own parameters from the configuration, the limit
// parameters from the limits, on every enable), so a backup never carries them.
namespace robstride::param_backup {

// A slow or busy bus loses single answers: each read is asked this many times before a dump
// leaves it out.
inline constexpr int kReadAttempts = 3;

struct Failure {
  enum class Kind {
    bad_file,     // the dump text, or what it asks: nothing was written
    unreachable,  // the daemon (or the bus) did not answer at all
    motor,        // the motor refused or did not answer
  };
  Kind kind = Kind::motor;
  std::string message;  // what failed and what to do, without a program's name
};

// Said to the user while it works: a read asked again, a parameter this model lacks.
using Notes = std::function<void(const std::string&)>;

struct Dump {
  client::MotorIdentity motor;
  std::string text;  // the YAML file
  std::size_t written = 0;
  std::map<std::string, std::string> not_read;  // parameter (or "firmware"): the last answer
};

[[nodiscard]] bool in_backup(const protocol::ParamInfo& info);

// Reads every parameter a backup holds from `motor`. What still gets no answer after kReadAttempts
// is left out and listed under not_read in the file, which then says it is not the whole motor.
std::variant<Dump, Failure> dump(client::Requester& requester, const std::string& motor, const Notes& notes);
// That the dump is incomplete, which parameters, and what to do; empty when it is whole.
[[nodiscard]] std::string incomplete_message(const std::string& motor, const Dump& dump);

struct LoadPlan {
  client::MotorIdentity target;
  std::vector<std::pair<const protocol::ParamInfo*, double>> writes;
};

// Parses and checks a whole dump (`text`, called `source` in messages) against `motor` before
// anything is written: only parameters a backup holds, numbers, and a dump of the same model
// unless `force` (`force_option` says how to ask for it). A dump of another motor is said.
std::variant<LoadPlan, Failure> plan_load(client::Requester& requester, const std::string& motor,
                                          const std::string& text, const std::string& source, bool force,
                                          std::string_view force_option, const Notes& notes);

struct Loaded {
  std::size_t written = 0;        // written and read back, in the plan's order
  std::optional<Failure> failed;  // what stopped it, when it did not finish
  std::string stored;             // the save's answer, when asked to store
};

// Why a load must stop before its next write (an e-stop, a disable), or nothing to go on.
using StopCheck = std::function<std::optional<std::string>()>;

// Writes and reads back each parameter of `plan` (the zero frame first, which the daemon refuses on
// an enabled motor, so that such a load writes nothing), then saves to flash when `store`. `stop`
// is asked before every write.
Loaded load(client::Requester& requester, const LoadPlan& plan, bool store, const StopCheck& stop);

}  // namespace robstride::param_backup
