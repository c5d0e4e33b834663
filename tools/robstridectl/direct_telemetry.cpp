// SPDX-License-Identifier: Apache-2.0
#include "direct_telemetry.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <thread>

#include "direct_ops.hpp"
#include "exit_codes.hpp"
#include "robstride/protocol/firmware.hpp"

namespace robstridectl {

namespace rp = robstride::protocol;
namespace core = robstride::core;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kHowPolled = "polled with parameter reads: nothing on the motors changes";

struct Sample {
  int id = 0;
  bool answered = false;
  int run_mode = -1;
  double position = 0, velocity = 0, current = 0, vbus = 0;
};

std::optional<double> read(DirectOps& ops, std::uint16_t index) {
  const auto r = ops.read_param(index);
  return r.status == core::AdminStatus::ok ? std::optional<double>(r.value) : std::nullopt;
}

Sample poll(DirectRequester& bus, std::uint8_t id) {
  DirectOps ops(bus.link(), DirectTarget{id, bus.host_id()});
  Sample s;
  s.id = id;
  const auto run_mode = read(ops, rp::param_index::run_mode);
  if (!run_mode) {
    return s;  // one silence is enough: the rest would wait as long each
  }
  s.run_mode = static_cast<int>(*run_mode);
  const auto position = read(ops, rp::param_index::mech_pos);
  const auto velocity = read(ops, rp::param_index::mech_vel);
  const auto current = read(ops, rp::param_index::iqf);
  const auto vbus = read(ops, rp::param_index::vbus);
  s.answered = position && velocity && current && vbus;
  s.position = position.value_or(0);
  s.velocity = velocity.value_or(0);
  s.current = current.value_or(0);
  s.vbus = vbus.value_or(0);
  return s;
}

std::string_view run_mode_label(int run_mode) {
  switch (run_mode) {
    case rp::run_mode::operation_control:
      return "mit";
    case rp::run_mode::profile_position:
      return "position (PP)";
    case rp::run_mode::velocity:
      return "velocity";
    case rp::run_mode::current:
      return "current";
    case rp::run_mode::csp:
      return "position (CSP)";
    default:
      return "?";
  }
}

// The ids of `motors`, or nothing after saying which is not one.
std::optional<std::vector<std::uint8_t>> ids_of(const std::vector<std::string>& motors, std::ostream& err) {
  if (motors.empty()) {
    err << "robstridectl: --direct: name the motors by CAN id (robstridectl --direct IFACE scan finds them)\n";
    return std::nullopt;
  }
  std::vector<std::uint8_t> ids;
  for (const auto& m : motors) {
    const auto id = DirectRequester::parse_motor_id(m);
    if (!id) {
      err << fmt::format("robstridectl: --direct names a motor by its CAN id (1..127), not '{}'\n", m);
      return std::nullopt;
    }
    ids.push_back(*id);
  }
  return ids;
}

json sample_json(const Sample& s, const std::string& interface) {
  if (!s.answered) {
    return json{{"id", s.id}, {"where", fmt::format("{}:{}", interface, s.id)}, {"answered", false}};
  }
  return json{{"id", s.id},
              {"where", fmt::format("{}:{}", interface, s.id)},
              {"answered", true},
              {"run_mode", s.run_mode},
              {"position", s.position},
              {"velocity", s.velocity},
              {"current", s.current},
              {"vbus", s.vbus}};
}

std::string sample_line(const Sample& s, const std::string& interface) {
  if (!s.answered) {
    return fmt::format("{}:{:<4} no answer (is it powered, and does it answer --host-id?)", interface, s.id);
  }
  return fmt::format(
      "{}:{:<4} run_mode {} {:<15} position {:8.3f} rad  velocity {:7.3f} rad/s  iq {:6.2f} A  "
      "vbus {:5.1f} V",
      interface, s.id, s.run_mode, run_mode_label(s.run_mode), s.position, s.velocity, s.current, s.vbus);
}

int print_round(DirectRequester& bus, const std::vector<std::uint8_t>& ids, const std::string& interface, bool as_json,
                std::ostream& out) {
  int code = kExitOk;
  json all = json::array();
  for (const auto id : ids) {
    const Sample s = poll(bus, id);
    code = s.answered ? code : kExitMotorError;
    if (as_json) {
      all.push_back(sample_json(s, interface));
    } else {
      out << sample_line(s, interface) << '\n';
    }
  }
  if (as_json) {
    out << all.dump() << '\n';
  }
  out << std::flush;
  return code;
}

}  // namespace

int run_direct_status(DirectRequester& bus, const std::vector<std::string>& motors, bool as_json, std::ostream& out,
                      std::ostream& err) {
  const auto ids = ids_of(motors, err);
  if (!ids) {
    return kExitUsage;
  }
  if (!as_json) {
    out << fmt::format("({})\n", kHowPolled);
  }
  return print_round(bus, *ids, bus.interface(), as_json, out);
}

int run_direct_watch(DirectRequester& bus, const std::vector<std::string>& motors, double duration_s, bool as_json,
                     std::ostream& out, std::ostream& err) {
  const auto ids = ids_of(motors, err);
  if (!ids) {
    return kExitUsage;
  }
  const bool terminal = isatty(STDOUT_FILENO) == 1;
  const auto start = Clock::now();
  constexpr auto kRefresh = std::chrono::milliseconds(100);
  int code = kExitOk;
  while (duration_s <= 0 || Clock::now() - start < std::chrono::duration<double>(duration_s)) {
    const auto round_start = Clock::now();
    if (terminal && !as_json) {
      out << "\x1b[H\x1b[2J" << fmt::format("{} ({}; Ctrl-C ends)\n", bus.interface(), kHowPolled);
    }
    code = std::max(code, print_round(bus, *ids, bus.interface(), as_json, out));
    std::this_thread::sleep_until(round_start + kRefresh);
  }
  return code;
}

int run_direct_record(DirectRequester& bus, const std::vector<std::string>& motors, const std::string& file,
                      double duration_s, std::ostream& out, std::ostream& err) {
  const auto ids = ids_of(motors, err);
  if (!ids) {
    return kExitUsage;
  }
  std::ofstream f;
  if (file != "-") {
    f.open(file);
    if (!f) {
      err << fmt::format("robstridectl: cannot write {}; check the directory and permissions\n", file);
      return kExitUsage;
    }
  }
  std::ostream& csv = file == "-" ? out : f;
  csv << "time_s,motor,answered,run_mode,position,velocity,current,vbus\n";
  const auto start = Clock::now();
  std::size_t rows = 0;
  std::size_t silent = 0;
  while (Clock::now() - start < std::chrono::duration<double>(duration_s)) {
    for (const auto id : *ids) {
      const Sample s = poll(bus, id);
      csv << fmt::format("{:.6f},{}:{},{},{},{},{},{},{}\n",
                         std::chrono::duration<double>(Clock::now() - start).count(), bus.interface(), id,
                         s.answered ? 1 : 0, s.run_mode, s.position, s.velocity, s.current, s.vbus);
      ++rows;
      silent += s.answered ? 0 : 1;
    }
  }
  csv.flush();
  if (file != "-") {
    out << fmt::format("{} rows written to {} ({}; {} without an answer)\n", rows, file, kHowPolled, silent);
  }
  return silent == rows && rows > 0 ? kExitMotorError : kExitOk;
}

}  // namespace robstridectl
