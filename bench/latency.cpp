// SPDX-License-Identifier: Apache-2.0
// Client-to-motor latency through robstrided's real pieces, in one process:
// a simulated bus on its own thread, a bus loop on its bus thread (its motors
// clock- or setpoint-triggered, spread or grouped), the DDS bridge, and a
// client on a participant of its own. For each setpoint the
// client writes, two times from the write: until the MIT frame carrying it
// has ended on the simulated wire (as the sim bus thread sees it), and until the client
// receives the first state sample that shows it applied and holds the motor's answer to that frame. One JSON line with
// both distributions; scripts/bench runs ddsperf ping/pong beside it.
// --security sign|encrypt runs both participants secured, with a keystore made
// for the run (docs/security.md), so the report can give what each costs.
// --transport serial puts RobStride's USB-CAN adapter between the bus loop and the wire: the loop's
// port is a SerialPort on a pty whose other end is the simulated adapter, in the AT framing.
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>
#include <vector>

#include "robstride/can/frame_bits.hpp"
#include "robstride/can/open_port.hpp"
#include "robstride/clock/clock.hpp"
#include "robstride/core/bus_loop.hpp"
#include "robstride/core/bus_thread.hpp"
#include "robstride/core/limits.hpp"
#include "robstride/dds/bridge.hpp"
#include "robstride/dds/client_id.hpp"
#include "robstride/dds/messages.hpp"
#include "robstride/protocol/codec.hpp"
#include "robstride/security/keystore.hpp"
#include "robstride/security/smime.hpp"
#include "robstride/sim/pty_adapter_port.hpp"
#include "robstride/sim/sim_bus.hpp"

namespace {

using namespace robstride;

// Setpoint i carries position (i mod kMarks) · kMarkStep - 1: distinct on the
// wire (16-bit over ±4π resolves 0.4 mrad) and inside the limits.
constexpr int kMarks = 200;
constexpr float kMarkStep = 0.01F;

float mark_position(int mark) { return static_cast<float>(mark) * kMarkStep - 1.0F; }

// When the frame for each mark ended on the wire, written by the sim bus thread; and the shortest
// command and reply frames of the timed motor the wire carried (with their stuff bits), for the floors.
struct WireStamps {
  std::array<std::atomic<std::int64_t>, kMarks> end_ns{};
  std::atomic<std::int64_t> command_frame_ns{std::numeric_limits<std::int64_t>::max()};
  std::atomic<std::int64_t> reply_frame_ns{std::numeric_limits<std::int64_t>::max()};
};

void keep_shortest(std::atomic<std::int64_t>& shortest, std::int64_t ns) {
  if (ns < shortest.load(std::memory_order_relaxed)) {
    shortest.store(ns, std::memory_order_relaxed);  // only the sim bus thread writes it
  }
}

std::vector<double> percentiles_us(std::vector<std::int64_t> ns) {
  std::sort(ns.begin(), ns.end());
  std::vector<double> out;
  for (const double q : {0.5, 0.9, 0.99, 1.0}) {
    const auto index = std::min(static_cast<std::size_t>(q * static_cast<double>(ns.size())), ns.size() - 1);
    out.push_back(static_cast<double>(ns[index]) / 1000.0);
  }
  return out;
}

nlohmann::json distribution(const std::vector<std::int64_t>& ns) {
  if (ns.empty()) {
    return nullptr;
  }
  const auto p = percentiles_us(ns);
  std::vector<double> samples_us;
  samples_us.reserve(ns.size());
  for (const auto v : ns) {
    samples_us.push_back(static_cast<double>(v) / 1000.0);
  }
  return {{"count", ns.size()}, {"p50_us", p[0]}, {"p90_us", p[1]},
          {"p99_us", p[2]},     {"max_us", p[3]}, {"samples_us", samples_us}};
}

// The daemon's diagnostics windows: the median of their p50s and p99s, and the largest max.
nlohmann::json published_windows(std::vector<std::int64_t> p50, std::vector<std::int64_t> p99, std::int64_t max) {
  if (p50.empty()) {
    return nullptr;
  }
  const auto median_us = [](std::vector<std::int64_t>& v) {
    std::sort(v.begin(), v.end());
    return static_cast<double>(v[v.size() / 2]) / 1000.0;
  };
  return {{"windows", p50.size()},
          {"p50_us", median_us(p50)},
          {"p99_us", median_us(p99)},
          {"max_us", static_cast<double>(max) / 1000.0}};
}

// What the simulated wire and motor charged the timed motor in this run: the floors' parts.
nlohmann::json wire_charges(const WireStamps& stamps, const sim::MotorConfig& motor) {
  const auto us = [](std::int64_t ns) {
    return ns == std::numeric_limits<std::int64_t>::max() ? nlohmann::json(nullptr)
                                                          : nlohmann::json(static_cast<double>(ns) / 1000.0);
  };
  return {{"command_frame_us", us(stamps.command_frame_ns.load())},
          {"reply_frame_us", us(stamps.reply_frame_ns.load())},
          {"reply_latency_us", us(motor.quirks.reply_latency_ns)}};
}

// One process holds one DDS Security permission set (Cyclone's access-control plugin), so the
// bridge and the client here share one identity, allowed every topic under the prefix.
dds::SecurityFiles bench_identity(const std::filesystem::path& dir, const std::string& prefix,
                                  security::Protection protection) {
  security::init_keystore(dir, security::KeystoreOptions{prefix, protection, {}});
  security::add_identity(dir, "bench", dds::Role::operator_role);
  dds::SecurityFiles files = dds::enclave_files(dir, "bench");
  const auto read = [](const std::filesystem::path& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  std::string permissions = read(dir / "enclaves" / "bench" / "permissions.xml");
  const auto rules_begin = permissions.find("<publish>");
  const auto rules_end = permissions.find("</allow_rule>");
  const std::string everything = fmt::format(
      "<publish><topics><topic>{0}*</topic></topics></publish>"
      "<publish><topics><topic>{0}*</topic></topics><partitions><partition>*</partition></partitions></publish>"
      "<subscribe><topics><topic>{0}*</topic></topics></subscribe>"
      "<subscribe><topics><topic>{0}*</topic></topics><partitions><partition>*</partition></partitions></subscribe>\n",
      prefix);
  permissions.replace(rules_begin, rules_end - rules_begin, everything);
  const security::PemPair ca{read(dir / "public" / "ca.cert.pem"), read(dir / "private" / "ca.key.pem")};
  std::filesystem::remove(files.permissions);
  std::ofstream(files.permissions) << security::sign_document(permissions, ca);
  return files;
}

int run(int argc, char** argv) {
  CLI::App app{"latency: client setpoint -> CAN frame and -> state, through robstrided's bus loop and DDS bridge"};
  int samples = 2000;
  double rate_hz = 1000;
  int priority = 0;
  std::string prefix = fmt::format("rt/latency_bench_{}/", ::getpid());
  app.add_option("--samples", samples, "Setpoints to time")->check(CLI::Range(10, 1000000));
  app.add_option("--rate", rate_hz, "The motor's rate, Hz")->check(CLI::Range(10.0, 2000.0));
  app.add_option("--priority", priority, "SCHED_FIFO priority of the bus thread (0: none)")->check(CLI::Range(0, 99));
  std::string trigger_name = "clock";
  std::string schedule_name = "spread";
  int motors = 2;
  app.add_option("--trigger", trigger_name, "What sends the motors' frames: clock or setpoint")
      ->check(CLI::IsMember(core::names_in(core::kTriggers)));
  app.add_option("--schedule", schedule_name, "The bus's schedule: spread or grouped")
      ->check(CLI::IsMember(core::names_in(core::kSchedulePlans)));
  app.add_option("--motors", motors, "Motors on the bus (the first is timed, the others held)")
      ->check(CLI::Range(1, 8));
  std::string protection_name = "none";
  app.add_option("--security", protection_name, "DDS Security: none, sign or encrypt")
      ->check(CLI::IsMember({"none", "sign", "encrypt"}));
  std::string transport = "socketcan";
  app.add_option("--transport", transport,
                 "Between the bus loop and the wire: socketcan (the simulated bus's own port) or serial (a "
                 "SerialPort on a pty to the simulated USB-CAN adapter, 921600 baud)")
      ->check(CLI::IsMember({"socketcan", "serial"}));
  CLI11_PARSE(app, argc, argv);
  std::optional<dds::SecurityFiles> identity;
  const std::filesystem::path keystore = std::filesystem::temp_directory_path() / fmt::format("latency-{}", ::getpid());
  if (const auto protection = security::parse_protection(protection_name)) {
    identity = bench_identity(keystore, prefix, *protection);
  }

  const MonotonicClock clock;
  sim::SimBus bus(sim::SimBusConfig{}, clock);
  core::BusSettings settings;
  settings.name = "latency";
  settings.schedule = core::schedule_plan_named(schedule_name).value_or(core::SchedulePlan::spread);
  for (int k = 1; k <= motors; ++k) {
    core::MotorSettings extra;
    extra.name = fmt::format("m{}", k);
    extra.id = static_cast<std::uint8_t>(k);
    extra.spec = protocol::model_spec(protocol::Model::rs00);
    extra.rate_hz = rate_hz;
    extra.trigger = core::trigger_named(trigger_name).value_or(core::Trigger::clock);
    extra.min_rate_hz = extra.trigger == core::Trigger::setpoint ? 20 : 0;
    extra.limits = core::limits_from_ranges(extra.spec.ranges);
    extra.command_timeout_ms = 60'000;
    extra.enable_on_start = true;
    settings.motors.push_back(extra);
    bus.add_motor(sim::default_motor_config(extra.spec.model, extra.id));
  }
  const core::MotorSettings& m = settings.motors.front();
  WireStamps stamps;
  // Stamped with the bus's time of the frame's end: it started when the sim bus thread took it (after
  // it was sent) and held the wire for its bit time, however late that thread then woke to end it.
  const std::uint32_t bitrate = sim::SimBusConfig{}.bitrate;
  bus.set_frame_observer([&stamps, spec = m.spec, bitrate](const protocol::CanFrame& frame, std::int64_t end_ns) {
    const auto reply = protocol::decode_reply(frame, spec);
    if (reply.ok()) {
      if (const auto* f = std::get_if<protocol::Feedback>(&reply.value()); f != nullptr && f->motor_id == 1) {
        keep_shortest(stamps.reply_frame_ns, can::frame_duration_ns(frame, bitrate));
      }
      return;
    }
    const auto decoded = protocol::decode_request(frame, spec);
    if (!decoded.ok()) {
      return;
    }
    if (const auto* mit = std::get_if<protocol::MitCommand>(&decoded.value()); mit != nullptr && mit->motor_id == 1) {
      keep_shortest(stamps.command_frame_ns, can::frame_duration_ns(frame, bitrate));
      const int mark = static_cast<int>(std::lround((mit->position + 1.0F) / kMarkStep));
      if (mark >= 0 && mark < kMarks) {
        auto& slot = stamps.end_ns[static_cast<std::size_t>(mark)];
        std::int64_t expected = 0;
        slot.compare_exchange_strong(expected, end_ns);  // the first frame carrying it
      }
    }
  });
  std::unique_ptr<sim::PtyAdapterPort> adapter;
  std::unique_ptr<can::Port> port;
  const std::filesystem::path tty = std::filesystem::temp_directory_path() / fmt::format("latency-tty-{}", ::getpid());
  if (transport == "serial") {
    adapter = std::make_unique<sim::PtyAdapterPort>(tty.string());
    bus.attach(*adapter);
    auto opened = can::open_port("serial:" + tty.string(), can::PortOptions{});
    if (!opened.ok()) {
      throw std::runtime_error(opened.error().message);
    }
    port = std::move(opened).value();
  } else {
    port = bus.connect("robstrided");
  }
  bus.start();
  core::BusLoop loop(settings, *port, clock.now_ns());
  core::BusThread thread(loop);
  core::RealtimeSettings realtime;
  realtime.priority = priority;
  const auto problems = thread.start(realtime);
  dds::BridgeSettings bridge_settings;
  bridge_settings.topic_prefix = prefix;
  // One sample per completed cycle: spread, every motor's reply completes a cycle of its own, and a
  // cap at the motor rate would hold the timed motor's state back up to half a period.
  bridge_settings.state_rate_hz = std::min(2000.0, rate_hz * motors);
  bridge_settings.security = identity;
  bridge_settings.diagnostics_rate_hz = 10;  // windows of the state's age at publication
  dds::Bridge bridge(bridge_settings, {&loop}, nullptr);
  bridge.start();

  const dds::TopicNames names(prefix);
  dds::Participant participant(DDS_DOMAIN_DEFAULT, identity ? &*identity : nullptr);
  dds::Topic command_topic(participant, robstride_msgs_msg_dds__Command__desc, names.command, dds::Qos());
  dds::Topic state_topic(participant, robstride_msgs_msg_dds__BusState__desc, names.state, dds::Qos());
  dds::Writer<dds::msg::Command> commands(participant, command_topic, dds::Qos::with(dds::qos::command_writer));
  dds::Reader<dds::msg::BusState> state(participant, state_topic, dds::Qos::with(dds::qos::state));
  dds::Topic diagnostics_topic(participant, robstride_msgs_msg_dds__BusDiagnostics__desc, names.diagnostics,
                               dds::Qos());
  dds::Reader<dds::msg::BusDiagnostics> diagnostics(participant, diagnostics_topic,
                                                    dds::Qos::with(dds::qos::diagnostics));
  // The client waits for state as a client would, on a waitset: a polling sleep would add its own
  // wake-up (and timer slack) to every figure.
  dds::WaitSet state_arrived(participant);
  const dds::ReadCondition state_readable(state);
  state_arrived.attach(state_readable);
  while (commands.matched_readers() == 0 || state.matched_writers() == 0 ||
         loop.channel(0).status().lifecycle != core::Lifecycle::enabled) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }

  const std::string client_id = dds::unique_client_id("latency_bench");
  std::string motor_name = m.name;
  // Matched is not yet delivering: a secured pair still exchanges its data keys, and the first
  // best-effort commands are dropped meanwhile. Timing starts once one setpoint came back applied.
  std::uint64_t warm_up = 0;
  for (bool applied = false; !applied;) {
    dds::msg::MotorSetpoint setpoint{};
    dds::set_text(setpoint.motor, motor_name);
    setpoint.position = mark_position(0);
    setpoint.kp = 5.0F;
    setpoint.kd = 0.5F;
    dds::msg::Command command{};
    dds::set_text(command.client_id, client_id);
    command.sequence_number = ++warm_up;
    command.setpoints = {1, 1, &setpoint, false};
    commands.write(command);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    state.take([&](const dds::msg::BusState& s) {
      applied = applied || (s.motors._length > 0 && s.motors._buffer[0].applied_sequence > 0);
    });
  }
  std::vector<std::int64_t> to_wire;
  std::vector<std::int64_t> to_state;
  std::vector<std::int64_t> state_age;  // newest reply in the sample -> the client has the sample
  // The daemon's own state age at publication (its diagnostics), one p50/p99/max per window.
  std::vector<std::int64_t> published_p50;
  std::vector<std::int64_t> published_p99;
  std::int64_t published_max = 0;
  const auto take_diagnostics = [&] {
    diagnostics.take([&](const dds::msg::BusDiagnostics& d) {
      if (d.state_age_p50_ns > 0) {
        published_p50.push_back(d.state_age_p50_ns);
        published_p99.push_back(d.state_age_p99_ns);
        published_max = std::max(published_max, d.state_age_max_ns);
      }
    });
  };
  std::uint64_t lost = 0;
  for (int i = 1; i <= samples; ++i) {
    const int mark = i % kMarks;
    stamps.end_ns[static_cast<std::size_t>(mark)].store(0);
    dds::msg::MotorSetpoint setpoint{};
    dds::set_text(setpoint.motor, motor_name);
    setpoint.mode = 0;
    setpoint.position = mark_position(mark);
    setpoint.kp = 5.0F;
    setpoint.kd = 0.5F;
    dds::msg::Command command{};
    dds::set_text(command.client_id, client_id);
    command.sequence_number = warm_up + static_cast<std::uint64_t>(i);
    command.setpoints = {1, 1, &setpoint, false};
    const std::int64_t written = clock.now_ns();
    commands.write(command);
    std::int64_t seen = 0;
    const std::int64_t give_up = written + 200'000'000;
    auto& frame_end = stamps.end_ns[static_cast<std::size_t>(mark)];
    while (seen == 0 && clock.now_ns() < give_up) {
      state.take([&](const dds::msg::BusState& s) {
        if (seen != 0 || s.motors._length == 0) {
          return;
        }
        // The first sample with the motor's answer to the frame that carried this setpoint.
        const dds::msg::MotorState& first = s.motors._buffer[0];
        const std::int64_t feedback_ns = s.monotonic_ns - first.feedback_age_ns;
        const std::int64_t frame_ns = frame_end.load();
        if (first.applied_sequence >= command.sequence_number && first.feedback_age_ns >= 0 && frame_ns != 0 &&
            feedback_ns >= frame_ns) {
          seen = clock.now_ns();
          state_age.push_back(seen - s.newest_feedback_ns);
        }
      });
      if (seen == 0) {
        state_arrived.wait(std::max<std::int64_t>(0, give_up - clock.now_ns()));
      }
    }
    take_diagnostics();
    const std::int64_t on_wire = frame_end.load();
    if (seen == 0 || on_wire == 0) {  // the command topic is best-effort: a sample can go missing
      ++lost;
    } else {
      to_wire.push_back(on_wire - written);
      to_state.push_back(seen - written);
    }
    // The next write finds the pipeline empty, more than a period after the last frame (a
    // setpoint-triggered motor's max rate lets it go at once), at a phase of the motor's period
    // that varies, so the wait for a clock slot is sampled evenly.
    const auto period_us = static_cast<int>(1e6 / rate_hz);
    std::this_thread::sleep_for(std::chrono::microseconds(2000 + period_us + (i * 7919) % period_us));
  }
  bridge.stop();
  thread.request_shutdown();
  thread.join();
  bus.stop();
  std::filesystem::remove_all(keystore);
  const nlohmann::json out{{"rate_hz", rate_hz},
                           {"trigger", trigger_name},
                           {"schedule", schedule_name},
                           {"motors", motors},
                           {"security", protection_name},
                           {"transport", transport},
                           {"priority", priority},
                           {"realtime_problems", problems},
                           {"samples", samples},
                           {"lost", lost},
                           {"setpoint_to_wire", distribution(to_wire)},
                           {"setpoint_to_state", distribution(to_state)},
                           {"state_age_at_client", distribution(state_age)},
                           {"state_age_at_publication", published_windows(published_p50, published_p99, published_max)},
                           {"wire", wire_charges(stamps, sim::default_motor_config(m.spec.model, m.id))}};
  fmt::print("{}\n", out.dump());
  return 0;  // a lost setpoint (best-effort commands) is a measurement, reported as such
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "latency: {}\n", e.what());
    return 1;
  }
}
