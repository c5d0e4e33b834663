// SPDX-License-Identifier: Apache-2.0
// robstrided's core and DDS bridge in this process, on a simulated bus running
// in real time, and a DDS client on the same topics (a prefix of its own per
// rig, so tests never see each other). Waits poll a condition up to a
// deadline; the deadline only ends a failing test.
#pragma once

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "robstride/clock/clock.hpp"
#include "robstride/core/bus_thread.hpp"
#include "robstride/dds/bridge.hpp"
#include "robstride/dds/messages.hpp"
#include "robstride/dds/wire.hpp"
#include "robstride/sim/sim_bus.hpp"

namespace ddsrig {

using namespace robstride;

inline core::MotorSettings motor(std::string name, std::uint8_t id, protocol::Model model) {
  core::MotorSettings m;
  m.name = std::move(name);
  m.id = id;
  m.spec = protocol::model_spec(model);
  m.rate_hz = 200;
  m.limits = core::limits_from_ranges(m.spec.ranges);
  m.hold = core::default_hold_gains(m.spec.ranges);
  m.command_timeout_ms = 200;
  return m;
}

// Polls `condition` every millisecond for up to `seconds`.
inline bool eventually(const std::function<bool()>& condition, double seconds = 10.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (condition()) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return condition();
}

inline std::string unique_prefix() {
  static std::atomic<int> count{0};
  return "rt/test" + std::to_string(getpid()) + "_" + std::to_string(++count) + "/";
}

// Keeps the tests' DDS traffic on loopback, as the daemon's shipped configuration does.
// Called before the first participant, when no DDS thread exists yet.
inline void use_loopback_config() {
  setenv("CYCLONEDDS_URI", ROBSTRIDE_CYCLONEDDS_XML, 0);  // NOLINT(concurrency-mt-unsafe)
}

struct Daemon {
  explicit Daemon(std::vector<core::MotorSettings> motors = {motor("hip", 1, protocol::Model::rs00),
                                                             motor("knee", 2, protocol::Model::rs03)},
                  dds::BusObserver* observer = nullptr)
      : prefix(unique_prefix()) {
    use_loopback_config();
    settings.name = "leg";
    settings.motors = std::move(motors);
    for (const auto& m : settings.motors) {
      sim::MotorConfig c = sim::default_motor_config(m.spec.model, m.id);
      c.quirks.announce_at_boot = false;
      c.protocol = m.protocol;
      bus.add_motor(c);
    }
    port = bus.connect("robstrided");
    bus.start();
    loop = std::make_unique<core::BusLoop>(settings, *port, clock.now_ns());
    thread = std::make_unique<core::BusThread>(*loop);
    thread->start();
    dds::BridgeSettings b;
    b.topic_prefix = prefix;
    b.state_rate_hz = 100;
    b.diagnostics_rate_hz = 10;
    bridge = std::make_unique<dds::Bridge>(b, std::vector<core::BusLoop*>{loop.get()}, observer);
    bridge->start();
  }

  ~Daemon() {
    bridge->stop();
    thread->request_shutdown();
    thread->join();
    bus.stop();
  }

  // Runs `read` on the simulator's own thread and returns what it returned:
  // the sim runs concurrently, so tests look at its motors only from there.
  template <typename Read>
  auto on_sim(Read read) -> decltype(read(std::declval<sim::SimBus&>())) {
    std::promise<decltype(read(std::declval<sim::SimBus&>()))> answer;
    auto future = answer.get_future();
    bus.post([&](sim::SimBus& b, std::int64_t) { answer.set_value(read(b)); });
    return future.get();
  }

  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;
  Daemon(Daemon&&) = delete;
  Daemon& operator=(Daemon&&) = delete;

  std::string prefix;
  MonotonicClock clock;
  sim::SimBus bus{sim::SimBusConfig{}, clock};
  core::BusSettings settings;
  std::unique_ptr<can::Port> port;
  std::unique_ptr<core::BusLoop> loop;
  std::unique_ptr<core::BusThread> thread;
  std::unique_ptr<dds::Bridge> bridge;
};

inline constexpr std::uint8_t kOk = robstride_msgs_msg_dds__Reply_Constants_OK;
inline constexpr std::uint8_t kRejected = robstride_msgs_msg_dds__Reply_Constants_REJECTED;
inline constexpr std::uint8_t kEnabled = robstride_msgs_msg_dds__MotorState_Constants_ENABLED;

// A client of the daemon's topics, with what it has received.
struct Client {
  explicit Client(const std::string& prefix, std::string id = "test-client")
      : names(prefix),
        client_id(std::move(id)),
        participant(0),
        state_topic(participant, robstride_msgs_msg_dds__BusState__desc, names.state, dds::Qos()),
        command_topic(participant, robstride_msgs_msg_dds__Command__desc, names.command, dds::Qos()),
        request_topic(participant, robstride_msgs_msg_dds__Request__desc, names.request, dds::Qos()),
        reply_topic(participant, robstride_msgs_msg_dds__Reply__desc, names.reply, dds::Qos()),
        parameters_topic(participant, robstride_msgs_msg_dds__Parameters__desc, names.parameters, dds::Qos()),
        events_topic(participant, robstride_msgs_msg_dds__Event__desc, names.events, dds::Qos()),
        diagnostics_topic(participant, robstride_msgs_msg_dds__BusDiagnostics__desc, names.diagnostics, dds::Qos()),
        state(participant, state_topic, dds::Qos::with(dds::qos::state)),
        commands(participant, command_topic, dds::Qos::with(dds::qos::command_writer)),
        requests(participant, request_topic, dds::Qos::with(dds::qos::request)),
        replies(participant, reply_topic, dds::Qos::with(dds::qos::reply)),
        events(participant, events_topic, dds::Qos::with(dds::qos::events)),
        diagnostics(participant, diagnostics_topic, dds::Qos::with(dds::qos::diagnostics)) {}

  // Waits until the daemon's readers and writers are matched.
  [[nodiscard]] bool connected() const {
    return eventually([&] {
      return commands.matched_readers() > 0 && requests.matched_readers() > 0 && replies.matched_writers() > 0 &&
             state.matched_writers() > 0 && events.matched_writers() > 0;
    });
  }

  struct MotorView {
    std::string name;
    std::uint8_t lifecycle = 0;
    std::uint8_t mode = 0;
    float position = 0;
    std::uint64_t applied_sequence = 0;
    bool configured = false;
    std::int64_t next_slot_ns = 0;
    std::int64_t sample_ns = 0;           // the sample's monotonic_ns
    std::int64_t newest_feedback_ns = 0;  // the sample's
    std::uint8_t id = 0;
  };

  // Takes state samples; returns the newest view of `motor`, if any arrived.
  std::optional<MotorView> latest(const std::string& motor) {
    state.take([&](const dds::msg::BusState& s) {
      ++state_samples;
      for (std::uint32_t i = 0; i < s.motors._length; ++i) {
        const auto& m = s.motors._buffer[i];
        views[m.name] =
            MotorView{m.name,       m.lifecycle,    m.mode,         m.position,           m.applied_sequence,
                      m.configured, m.next_slot_ns, s.monotonic_ns, s.newest_feedback_ns, m.id};
      }
    });
    const auto it = views.find(motor);
    return it == views.end() ? std::nullopt : std::optional<MotorView>(it->second);
  }

  struct ReplyView {
    std::uint8_t status = 0;
    std::string message;
    double value = 0;
    std::vector<std::uint8_t> found_ids;
    std::array<std::uint8_t, 4> version{};
  };

  // Sends `r` (client id and request id filled in) and waits for its final reply.
  std::optional<ReplyView> ask(dds::msg::Request r, double seconds = 10.0) {
    dds::set_text(r.client_id, client_id);
    r.request_id = ++last_request;
    if (!requests.write(r)) {
      return std::nullopt;
    }
    std::optional<ReplyView> got;
    eventually(
        [&] {
          replies.take([&](const dds::msg::Reply& reply) {
            if (client_id != reply.client_id || reply.request_id != r.request_id || reply.status == 4) {
              return;  // another client's, another request's, or progress
            }
            ReplyView v{reply.status, reply.message, reply.value, {}, {}};
            for (std::uint32_t k = 0; k < reply.found._length; ++k) {
              v.found_ids.push_back(reply.found._buffer[k].id);
            }
            std::copy(std::begin(reply.version), std::end(reply.version), v.version.begin());
            got = v;
          });
          return got.has_value();
        },
        seconds);
    return got;
  }

  bool send(const std::vector<dds::msg::MotorSetpoint>& setpoints, std::uint64_t sequence) {
    std::vector<dds::msg::MotorSetpoint> copy = setpoints;
    dds::msg::Command c{};
    dds::set_text(c.client_id, client_id);
    c.sequence_number = sequence;
    dds::point_at(c.setpoints, copy);
    return commands.write(c);
  }

  // Takes events; true once one of `kind` whose message contains `text` has arrived.
  bool saw_event(const std::string& kind, const std::string& text) {
    events.take([&](const dds::msg::Event& e) { event_log.emplace_back(std::string(e.kind) + ": " + e.message); });
    return std::any_of(event_log.begin(), event_log.end(), [&](const std::string& line) {
      return line.rfind(kind + ": ", 0) == 0 && line.find(text) != std::string::npos;
    });
  }

  dds::TopicNames names;
  std::string client_id;
  dds::Participant participant;
  dds::Topic state_topic, command_topic, request_topic, reply_topic, parameters_topic, events_topic, diagnostics_topic;
  dds::Reader<dds::msg::BusState> state;
  dds::Writer<dds::msg::Command> commands;
  dds::Writer<dds::msg::Request> requests;
  dds::Reader<dds::msg::Reply> replies;
  dds::Reader<dds::msg::Event> events;
  dds::Reader<dds::msg::BusDiagnostics> diagnostics;
  std::map<std::string, MotorView> views;
  std::vector<std::string> event_log;
  std::uint64_t state_samples = 0;
  std::uint64_t last_request = 0;
};

inline dds::msg::MotorSetpoint setpoint(std::string_view motor, core::ControlMode mode) {
  dds::msg::MotorSetpoint s{};
  dds::set_text(s.motor, motor);
  s.mode = dds::wire::to_wire(mode);
  return s;
}

inline dds::msg::Request request(core::AdminOp op, std::string_view motor) {
  dds::msg::Request r{};
  r.op = dds::wire::to_wire(op);
  dds::set_text(r.motor, motor);
  return r;
}

// Waits (up to `seconds`) until the state shows `motor` with its start-up configuration done.
inline bool configured(Client& client, const std::string& motor, double seconds = 10.0) {
  return eventually(
      [&] {
        const auto v = client.latest(motor);
        return v && v->configured;
      },
      seconds);
}

// Streams MIT setpoints to `target` (a name or BUS:ID) at `position` until the state shows
// `motor` enabled there, within `tolerance`.
inline bool reaches(Client& client, const std::string& target, const std::string& motor, float position,
                    std::uint64_t& seq, float tolerance = 0.03F) {
  return eventually([&] {
    auto s = setpoint(target, core::ControlMode::mit);
    s.position = position;
    s.kp = 20.0F;
    s.kd = 1.0F;
    client.send({s}, ++seq);
    const auto v = client.latest(motor);
    return v && v->lifecycle == kEnabled && std::fabs(v->position - position) < tolerance && v->applied_sequence > 0;
  });
}

}  // namespace ddsrig
