// SPDX-License-Identifier: Apache-2.0
#include "motor_table.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <ostream>

#include "robstride/protocol/faults.hpp"

namespace robstridectl {

namespace core = robstride::core;
namespace rp = robstride::protocol;

namespace {

std::string faults_text(const MotorView& m) {
  if (m.fault_bits == 0 && m.fault_word == 0) {
    return "-";
  }
  return rp::fault_names_any_model(static_cast<std::uint8_t>(m.fault_bits), m.fault_word);
}

std::string age_text(std::int64_t ns) { return ns < 0 ? "never" : fmt::format("{} ms", ns / 1'000'000); }

std::string state_cell(const MotorView& m, bool colour) {
  const bool unconfigured = awaiting_setup(m);
  std::string cell =
      fmt::format("{:<14}", unconfigured ? std::string_view("not configured") : lifecycle_name(m.lifecycle));
  // Red: the motor needs a person (a fault, gone from the bus, the e-stop, a set-up that failed).
  // Yellow: the daemon acted on its own (the command watchdog). Green: enabled.
  const auto state = m.lifecycle;
  const bool alarm = unconfigured || state == core::Lifecycle::fault || state == core::Lifecycle::offline ||
                     state == core::Lifecycle::estop;
  const bool acted = state == core::Lifecycle::timeout;
  if (!colour || (!alarm && !acted && state != core::Lifecycle::enabled)) {
    return cell;
  }
  return fmt::format("{}{}\x1b[0m", alarm ? "\x1b[31m" : acted ? "\x1b[33m" : "\x1b[32m", cell);
}

bool wanted(const MotorView& m, const std::vector<std::string>& only) {
  return only.empty() || std::find(only.begin(), only.end(), m.name) != only.end() ||
         std::find(only.begin(), only.end(), where(m)) != only.end();
}

}  // namespace

void SetupFailures::take(const EventView& event) {
  if (event.kind == "setup_failed" && !event.motor.empty()) {
    by_motor_[event.bus + '\n' + event.motor] = event.message;
  }
}

std::string SetupFailures::of(const MotorView& motor) const {
  for (const std::string& name : {motor.name, where(motor)}) {
    if (const auto it = by_motor_.find(motor.bus + '\n' + name); it != by_motor_.end()) {
      return it->second;
    }
  }
  return "";
}

bool awaiting_setup(const MotorView& motor) noexcept {
  const auto state = motor.lifecycle;
  return !motor.configured && state != core::Lifecycle::offline && state != core::Lifecycle::fault &&
         state != core::Lifecycle::estop;
}

void print_motor_table(const std::vector<BusView>& buses, const std::vector<std::string>& only,
                       const SetupFailures& failures, bool colour, std::ostream& out) {
  out << fmt::format("{:<10} {:<12} {:>3} {:<9} {:<14} {:>9} {:>9} {:>8} {:>6} {:<22} {:>8}\n", "bus", "motor", "id",
                     "mode", "state", "pos rad", "vel rad/s", "torque", "temp", "faults", "feedback");
  std::vector<const MotorView*> unconfigured;
  for (const auto& bus : buses) {
    for (const auto& m : bus.motors) {
      if (!wanted(m, only)) {
        continue;
      }
      if (awaiting_setup(m)) {
        unconfigured.push_back(&m);
      }
      out << fmt::format("{:<10} {:<12} {:>3} {:<9} {} {:>9.3f} {:>9.3f} {:>8.3f} {:>6.1f} {:<22} {:>8}\n", m.bus,
                         m.name, m.id, mode_name(m.mode), state_cell(m, colour), m.position, m.velocity, m.torque,
                         m.temperature, faults_text(m), age_text(m.feedback_age_ns));
    }
  }
  for (const MotorView* m : unconfigured) {
    const std::string why = failures.of(*m);
    out << fmt::format(
        "{}: not configured: the daemon has not yet applied and verified its start-up settings (canTimeout, "
        "run_mode, params), so enable and setpoints are refused; {}\n",
        m->name,
        why.empty() ? fmt::format("the daemon retries on its own; robstridectl events {} and its log say why", m->name)
                    : fmt::format("last attempt: {}", why));
  }
}

bool colour_wanted() {
  return isatty(STDOUT_FILENO) == 1 &&
         std::getenv("NO_COLOR") == nullptr;  // NOLINT(concurrency-mt-unsafe): robstridectl sets no variables
}

}  // namespace robstridectl
