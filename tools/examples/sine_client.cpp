// SPDX-License-Identifier: Apache-2.0
// Drives one motor of robstrided along a sine position (MIT mode) and prints
// its state ten times a second: the C++ side of the DDS interface, through
// lib/dds's thin RAII layer.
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

#include "robstride/dds/client_id.hpp"
#include "robstride/dds/daemon_identity.hpp"
#include "robstride/dds/messages.hpp"
#include "robstride/dds/wire.hpp"
#include "robstride/security/identity.hpp"

namespace {

using namespace robstride;
using Clock = std::chrono::steady_clock;

// A secured client writes its requests in its role's partition (robstride/dds/access_policy.hpp).
dds::Qos request_qos(const security::Identity* identity) {
  dds::Qos q = dds::Qos::with(dds::qos::request);
  if (identity != nullptr) {
    q.partition(identity->request_partition());
  }
  return q;
}

struct Session {
  Session(int domain, const std::string& prefix, const security::Identity* identity)
      : names(prefix),
        participant(static_cast<dds_domainid_t>(domain), identity == nullptr ? nullptr : &identity->files),
        state_topic(participant, robstride_msgs_msg_dds__BusState__desc, names.state, dds::Qos()),
        command_topic(participant, robstride_msgs_msg_dds__Command__desc, names.command, dds::Qos()),
        request_topic(participant, robstride_msgs_msg_dds__Request__desc, names.request, dds::Qos()),
        reply_topic(participant, robstride_msgs_msg_dds__Reply__desc, names.reply, dds::Qos()),
        state(participant, state_topic, dds::Qos::with(dds::qos::state)),
        commands(participant, command_topic, dds::Qos::with(dds::qos::command_writer)),
        requests(participant, request_topic, request_qos(identity)),
        replies(participant, reply_topic, dds::Qos::with(dds::qos::reply)),
        daemon_replies(replies.handle(), names.reply, prefix) {}

  // Sends `op` for `motor` and waits up to 5 s for its answer; the message, or nothing.
  // Replies count only from the daemon's own writer (docs/dds-interface.md, "Who is who").
  std::optional<std::string> ask(core::AdminOp op, const std::string& motor, bool& ok) {
    const auto end = Clock::now() + std::chrono::seconds(5);
    while (requests.matched_readers() == 0 || replies.matched_writers() == 0) {
      if (Clock::now() > end) {
        return std::nullopt;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    dds::msg::Request r{};
    dds::set_text(r.client_id, client_id);
    r.request_id = ++request_id;
    r.op = dds::wire::to_wire(op);
    dds::set_text(r.motor, motor);
    requests.write(r);
    std::optional<std::string> answer;
    while (!answer && Clock::now() < end) {
      replies.take_with_writer([&](const dds::msg::Reply& reply, dds_instance_handle_t writer) {
        const auto status = dds::wire::admin_status(reply.status);
        if (dds::text_of(reply.client_id) == client_id && reply.request_id == request_id &&
            status != core::AdminStatus::progress && daemon_replies.from_daemon(writer)) {
          ok = status == core::AdminStatus::ok;
          answer = std::string(dds::text_of(reply.message));
        }
      });
      for (const std::string& warning : daemon_replies.take_warnings()) {
        fmt::print(stderr, "sine_client: {}\n", warning);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return answer;
  }

  dds::TopicNames names;
  std::string client_id = dds::unique_client_id("sine_client");  // sequences are per client
  std::uint64_t request_id = 0;
  dds::Participant participant;
  dds::Topic state_topic, command_topic, request_topic, reply_topic;
  dds::Reader<dds::msg::BusState> state;
  dds::Writer<dds::msg::Command> commands;
  dds::Writer<dds::msg::Request> requests;
  dds::Reader<dds::msg::Reply> replies;
  dds::DaemonWriters daemon_replies;
};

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
  app.add_option("--domain", domain, "DDS domain of the daemon")->capture_default_str()->check(CLI::Range(0, 232));
  bool phase_lock = false;
  app.add_flag("--phase-lock", phase_lock,
               "Write each setpoint 0.5 ms before the motor's next slot (from the state samples) instead of on "
               "this program's own clock: one slot less of waiting");
  std::string keystore = security::default_keystore().string();
  std::string identity_name;
  app.add_option("--keystore", keystore, "DDS Security keystore")->capture_default_str();
  app.add_option("--identity", identity_name, "Join a secured domain as this identity (a controller or operator)");
  CLI11_PARSE(app, argc, argv);

  std::optional<security::Identity> identity;
  if (!identity_name.empty()) {
    try {
      identity = security::load_identity(keystore, identity_name);
    } catch (const std::exception& e) {
      fmt::print(stderr, "sine_client: --identity {}: {}\n", identity_name, e.what());
      return 2;
    }
  }
  Session session(domain, prefix, identity ? &*identity : nullptr);
  bool ok = false;
  const auto enabled = session.ask(core::AdminOp::enable, motor, ok);
  if (!enabled || !ok) {
    fmt::print(stderr, "sine_client: enable {}: {}\n", motor,
               enabled ? *enabled
                       : "no answer from robstrided within 5 s; is it running, with the same "
                         "CYCLONEDDS_URI and topic prefix?");
    return 1;
  }
  fmt::print("{}\n", *enabled);

  std::string motor_name = motor;
  dds::msg::MotorSetpoint setpoint{};
  dds::set_text(setpoint.motor, motor_name);
  setpoint.mode = 0;  // mit
  setpoint.kp = kp;
  setpoint.kd = kd;
  dds::msg::Command command{};
  dds::set_text(command.client_id, session.client_id);
  command.setpoints = {1, 1, &setpoint, false};

  const auto start = Clock::now();
  const auto period = std::chrono::duration<double>(1.0 / rate);
  auto next = start;
  auto next_print = start;
  std::uint64_t seen = 0;
  // steady_clock is CLOCK_MONOTONIC on Linux, the clock of next_slot_ns (same host).
  constexpr auto kLead = std::chrono::microseconds(500);  // the DDS hop, and a margin
  std::optional<Clock::time_point> next_slot;
  while (Clock::now() - start < std::chrono::duration<double>(duration)) {
    const double t = std::chrono::duration<double>(Clock::now() - start).count();
    setpoint.position = static_cast<float>(amplitude * std::sin(2.0 * M_PI * frequency * t));
    ++command.sequence_number;
    session.commands.write(command);
    session.state.take([&](const dds::msg::BusState& s) {
      for (std::uint32_t i = 0; i < s.motors._length; ++i) {
        const auto& m = s.motors._buffer[i];
        if (motor_name == m.name) {
          next_slot = Clock::time_point(std::chrono::nanoseconds(m.next_slot_ns));
        }
        if (motor_name == m.name && Clock::now() >= next_print) {
          next_print += std::chrono::milliseconds(100);
          ++seen;
          fmt::print("t {:6.2f} s  target {:+.3f}  position {:+.3f} rad  velocity {:+.3f} rad/s  torque {:+.3f} N·m\n",
                     t, setpoint.position, m.position, m.velocity, m.torque);
        }
      }
    });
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
  const auto disabled = session.ask(core::AdminOp::disable, motor, ok);
  fmt::print("{}\n", disabled ? *disabled : std::string("disable: no answer"));
  return seen > 0 && ok ? 0 : 1;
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
