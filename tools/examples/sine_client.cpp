// SPDX-License-Identifier: Apache-2.0
// Drives one motor of robstrided along a sine position (MIT mode) and prints
// its state ten times a second: the C++ side of the DDS interface, through
// the client library (lib/client, docs/client-library.md).
//
//   sine_client --motor shoulder --amplitude 0.5 --frequency 0.5 --duration 5
//   sine_client --keystore build/demo-keystore --identity controller ...   (DDS Security on)
//   sine_client --phase-lock ...   writes each setpoint just before the motor's next slot, which
//                                  every state sample gives (next_slot_ns, CLOCK_MONOTONIC)
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <thread>

#include "robstride/client/daemon_client.hpp"
#include "robstride/core/admin.hpp"
#include "robstride/core/motor_event.hpp"
#include "robstride/dds/domain.hpp"
#include "robstride/dds/wire.hpp"
#include "robstride/security/identity.hpp"

namespace {

using namespace robstride;
using Clock = std::chrono::steady_clock;

dds::msg::Request request(core::AdminOp op, const std::string& motor) {
  dds::msg::Request r{};
  r.op = dds::wire::to_wire(op);
  dds::set_text(r.motor, motor);
  return r;
}

// A state the daemon leaves only when asked to: enabling, switching modes and the command
// watchdog's timeout pass by themselves.
bool stopped(std::optional<core::Lifecycle> lifecycle) {
  return !lifecycle || *lifecycle == core::Lifecycle::disabled || *lifecycle == core::Lifecycle::fault ||
         *lifecycle == core::Lifecycle::offline || *lifecycle == core::Lifecycle::estop;
}

void print_warnings(client::DaemonClient& daemon) {
  for (const std::string& warning : daemon.take_warnings()) {
    fmt::print(stderr, "sine_client: {}\n", warning);
  }
}

int run(int argc, char** argv) {
  CLI::App app{"sine_client: drive one robstrided motor along a sine position and print its state"};
  std::string motor = "shoulder";
  std::string prefix = "rt/robstride/";
  double amplitude = 0.5;
  double frequency = 0.5;
  double duration = 5.0;
  double rate = 100.0;
  float kp = 20.0F;
  float kd = 1.0F;
  app.add_option("--motor", motor, "Motor name, or BUS:ID")->capture_default_str();
  app.add_option("--amplitude", amplitude, "rad")->capture_default_str()->check(CLI::Range(0.0, 3.0));
  app.add_option("--frequency", frequency, "Hz")->capture_default_str()->check(CLI::Range(0.01, 5.0));
  app.add_option("--duration", duration, "s")->capture_default_str()->check(CLI::Range(0.1, 3600.0));
  app.add_option("--rate", rate, "setpoints per second")->capture_default_str()->check(CLI::Range(1.0, 1000.0));
  app.add_option("--kp", kp, "MIT stiffness")->capture_default_str();
  app.add_option("--kd", kd, "MIT damping")->capture_default_str();
  app.add_option("--prefix", prefix, "Topic prefix of the daemon")->capture_default_str();
  int domain = 0;
  app.add_option("--domain", domain, dds::kDomainHelp)
      ->envname(dds::kDomainVariable)
      ->check(CLI::Range(0, dds::kMaxDomain));
  bool phase_lock = false;
  app.add_flag("--phase-lock", phase_lock,
               "Write each setpoint 0.5 ms before the motor's next slot (from the state samples) instead of on "
               "this program's own clock: one slot less of waiting");
  std::string keystore = security::default_keystore().string();
  std::string identity_name;
  app.add_option("--keystore", keystore, "DDS Security keystore")->capture_default_str();
  app.add_option("--identity", identity_name, "Join a secured domain as this identity (a controller or operator)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help is not an error; a wrong command line is exit 2
  }

  std::optional<security::Identity> identity;
  if (!identity_name.empty()) {
    try {
      identity = security::load_identity(keystore, identity_name);
    } catch (const std::exception& e) {
      fmt::print(stderr, "sine_client: --identity {}: {}\n", identity_name, e.what());
      return 2;
    }
  }
  client::DaemonClient daemon(domain, prefix, 5.0, identity ? &*identity : nullptr, "sine_client");
  if (!daemon.can_command()) {
    fmt::print(stderr, "sine_client: {}; use a controller or operator identity\n", daemon.command_refusal());
    return 2;
  }
  const auto enabled = daemon.ask(request(core::AdminOp::enable, motor));
  print_warnings(daemon);
  if (!enabled || !enabled->ok()) {
    fmt::print(stderr, "sine_client: enable {}: {}\n", motor,
               enabled ? enabled->message : daemon.unreachable_message());
    return 1;
  }
  fmt::print("{}\n", enabled->message);

  dds::msg::MotorSetpoint setpoint{};
  dds::set_text(setpoint.motor, motor);
  setpoint.mode = dds::wire::to_wire(core::ControlMode::mit);
  setpoint.kp = kp;
  setpoint.kd = kd;

  const auto start = Clock::now();
  const auto period = std::chrono::duration<double>(1.0 / rate);
  auto next = start;
  auto next_print = start;
  std::uint64_t seen = 0;
  // steady_clock is CLOCK_MONOTONIC on Linux, the clock of next_slot_ns (same host).
  constexpr auto kLead = std::chrono::microseconds(500);  // the DDS hop, and a margin
  std::optional<Clock::time_point> next_slot;
  // The motor as the daemon has it once it stopped after being enabled: a fault, an e-stop, a
  // disable, or a restarted daemon (which never enables a motor by itself). Setpoints then move
  // nothing. (Samples from before the enable come first, hence seen_enabled.)
  bool seen_enabled = false;
  std::optional<std::optional<core::Lifecycle>> left_enabled;
  while (Clock::now() - start < std::chrono::duration<double>(duration)) {
    const double t = std::chrono::duration<double>(Clock::now() - start).count();
    setpoint.position = static_cast<float>(amplitude * std::sin(2.0 * M_PI * frequency * t));
    daemon.send(setpoint);
    daemon.take_state([&](const client::BusView& bus) {
      for (const client::MotorView& m : bus.motors) {
        if (m.name != motor && client::where(m) != motor) {
          continue;
        }
        seen_enabled = seen_enabled || m.lifecycle == core::Lifecycle::enabled;
        if (seen_enabled && stopped(m.lifecycle)) {
          left_enabled = m.lifecycle;
        }
        next_slot = Clock::time_point(std::chrono::nanoseconds(m.next_slot_ns));
        if (Clock::now() >= next_print) {
          next_print += std::chrono::milliseconds(100);
          ++seen;
          fmt::print("t {:6.2f} s  target {:+.3f}  position {:+.3f} rad  velocity {:+.3f} rad/s  torque {:+.3f} N·m\n",
                     t, setpoint.position, m.position, m.velocity, m.torque);
        }
      }
    });
    if (const auto refusal = daemon.take_own_refusal()) {
      fmt::print(stderr, "sine_client: the daemon refused a setpoint: {}\n", *refusal);
      break;
    }
    if (left_enabled) {
      fmt::print(stderr, "sine_client: {} is {}, not enabled: stopping (enable it again to go on)\n", motor,
                 client::lifecycle_name(*left_enabled));
      return 1;
    }
    print_warnings(daemon);
    next += std::chrono::duration_cast<Clock::duration>(period);
    if (phase_lock && next_slot) {
      // The slot after the one this setpoint can still make, less the lead; on this program's own
      // period when that is already past.
      auto aimed = *next_slot - kLead;
      while (aimed <= Clock::now()) {
        aimed += std::chrono::duration_cast<Clock::duration>(period);
      }
      next = aimed;
    }
    std::this_thread::sleep_until(next);
  }
  const auto disabled = daemon.ask(request(core::AdminOp::disable, motor));
  fmt::print("{}\n", disabled ? disabled->message : "disable: " + daemon.unreachable_message());
  return seen > 0 && disabled && disabled->ok() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "sine_client: {}\n", e.what());
    return 1;
  }
}
