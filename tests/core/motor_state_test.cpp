// SPDX-License-Identifier: Apache-2.0
// MotorChannel's lifecycle as a table: from each state, each input, the state it must end in.
// The channel alone, driven by hand-made replies: no bus, no sim.
#include <catch2/catch.hpp>

#include <string>

#include "robstride/core/motor_channel.hpp"
#include "sim_rig.hpp"

using namespace robstride;
using core::Lifecycle;
namespace ms = core::motor_state;

namespace {

constexpr std::int64_t kMs = 1'000'000;

enum class From : std::uint8_t { disabled, enabling, enabled, holding, switching, fault, timeout, offline, estop };
enum class Input : std::uint8_t {
  enable,
  disable,
  estop,
  release,
  fault_reported,
  silence,
  answer,
  clear_fault,
  stale_slots
};

const char* name(From f) {
  constexpr const char* names[] = {"disabled", "enabling", "enabled", "holding", "switching",
                                   "fault",    "timeout",  "offline", "estop"};
  return names[static_cast<int>(f)];
}

const char* name(Input i) {
  constexpr const char* names[] = {"enable",  "disable", "e-stop",      "release",    "fault reported",
                                   "silence", "answer",  "clear fault", "stale slots"};
  return names[static_cast<int>(i)];
}

// One channel (an rs-03 in MIT, limits ±1 rad, margin 0.2) and the replies a motor would give.
struct Driver {
  Driver() : channel(settings(), 0xFD) {
    channel.set_configured(true);
    channel.set_run_mode(protocol::run_mode::operation_control);
    reply(protocol::MotorMode::reset);
  }

  static core::MotorSettings settings() {
    auto m = rig::motor("knee", 2, protocol::Model::rs03);
    m.limits.position_min = -1;
    m.limits.position_max = 1;
    m.position_limit_margin = 0.2F;
    m.position_limit_approach = 0.2F;
    return m;
  }

  void reply(protocol::MotorMode mode, std::uint8_t faults = 0) {
    protocol::Feedback fb;
    fb.motor_id = 2;
    fb.host_id = 0xFD;
    fb.mode = mode;
    fb.faults = faults;
    fb.position = position;
    channel.on_reply(fb, now);
  }
  // One slot answered the way the motor in `mode` answers.
  protocol::Message slot(protocol::MotorMode mode, const core::Setpoint* fresh = nullptr) {
    now += 2 * kMs;
    const protocol::Message sent = channel.command(now, fresh);
    reply(mode);
    return sent;
  }
  void fresh_setpoint() {
    core::Setpoint s = rig::mit(0, 0, 1, ++sequence);
    slot(protocol::MotorMode::run, &s);
  }
  void silent_slots(int n) {
    for (int i = 0; i < n; ++i) {
      now += 2 * kMs;
      channel.command(now, nullptr);
    }
  }
  [[nodiscard]] Lifecycle lifecycle() const { return channel.status().lifecycle; }

  void bring_to(From from) {
    switch (from) {
      case From::disabled:
        return;
      case From::enabling:
        REQUIRE(channel.request_enable() == core::EnableRefusal::none);
        return;
      case From::enabled:
      case From::holding:
      case From::timeout:
      case From::switching:
        REQUIRE(channel.request_enable() == core::EnableRefusal::none);
        for (int i = 0; i < 4 && lifecycle() != Lifecycle::enabled; ++i) {
          slot(protocol::MotorMode::run);
        }
        REQUIRE(lifecycle() == Lifecycle::enabled);
        fresh_setpoint();
        if (from == From::holding) {
          position = 1.3F;  // past the limit by more than the margin (trusted: within reach of 0 after a while)
          now += 200 * kMs;
          fresh_setpoint();
          REQUIRE(std::holds_alternative<ms::Holding>(channel.state()));
        } else if (from == From::timeout) {
          for (int i = 0; i < 20; ++i) {
            slot(protocol::MotorMode::run);
          }
        } else if (from == From::switching) {
          channel.request_mode(core::ControlMode::position);
        }
        return;
      case From::fault:
        reply(protocol::MotorMode::reset, 0x01);
        return;
      case From::offline:
        silent_slots(40);
        return;
      case From::estop:
        channel.set_estop(true);
        return;
    }
  }

  void apply(Input input) {
    switch (input) {
      case Input::enable:
        channel.request_enable();
        return;
      case Input::disable:
        channel.request_disable();
        return;
      case Input::estop:
        channel.set_estop(true);
        return;
      case Input::release:
        channel.set_estop(false);
        return;
      case Input::fault_reported:
        reply(protocol::MotorMode::reset, 0x01);
        return;
      case Input::silence:
        silent_slots(40);
        return;
      case Input::answer:
        reply(protocol::MotorMode::reset);
        return;
      case Input::clear_fault:
        channel.clear_fault();
        slot(protocol::MotorMode::reset);  // the clear goes out, the motor answers without a fault
        return;
      case Input::stale_slots:
        for (int i = 0; i < 20; ++i) {
          slot(lifecycle() == Lifecycle::enabled || lifecycle() == Lifecycle::timeout ? protocol::MotorMode::run
                                                                                      : protocol::MotorMode::reset);
        }
        return;
    }
  }

  core::MotorChannel channel;
  std::int64_t now = 0;
  float position = 0;
  std::uint64_t sequence = 0;
};

}  // namespace

TEST_CASE("motor lifecycle: from each state, each input, the state it ends in") {
  using L = Lifecycle;
  struct Row {
    From from;
    Input input;
    Lifecycle to;
  };
  const Row rows[] = {
      // Enable: only from disabled and timeout; refused from fault, offline and the e-stop.
      {From::disabled, Input::enable, L::enabling},
      {From::timeout, Input::enable, L::enabling},
      {From::fault, Input::enable, L::fault},
      {From::offline, Input::enable, L::offline},
      {From::estop, Input::enable, L::estop},
      // Disable: from every state that holds torque or is about to.
      {From::enabling, Input::disable, L::disabled},
      {From::enabled, Input::disable, L::disabled},
      {From::holding, Input::disable, L::disabled},
      {From::switching, Input::disable, L::disabled},
      {From::timeout, Input::disable, L::disabled},
      {From::fault, Input::disable, L::fault},
      {From::estop, Input::disable, L::estop},
      // The e-stop: from every state, and it stays through anything but its release.
      {From::disabled, Input::estop, L::estop},
      {From::enabling, Input::estop, L::estop},
      {From::enabled, Input::estop, L::estop},
      {From::holding, Input::estop, L::estop},
      {From::switching, Input::estop, L::estop},
      {From::fault, Input::estop, L::estop},
      {From::timeout, Input::estop, L::estop},
      {From::offline, Input::estop, L::estop},
      {From::estop, Input::fault_reported, L::estop},
      {From::estop, Input::release, L::disabled},
      {From::estop, Input::silence, L::offline},
      // A release without an e-stop changes nothing.
      {From::enabled, Input::release, L::enabled},
      {From::disabled, Input::release, L::disabled},
      // Faults: from every state but the e-stop.
      {From::disabled, Input::fault_reported, L::fault},
      {From::enabled, Input::fault_reported, L::fault},
      {From::holding, Input::fault_reported, L::fault},
      {From::timeout, Input::fault_reported, L::fault},
      {From::fault, Input::clear_fault, L::disabled},
      {From::disabled, Input::clear_fault, L::disabled},
      // Silence and answers.
      {From::enabled, Input::silence, L::offline},
      {From::disabled, Input::silence, L::offline},
      {From::offline, Input::answer, L::disabled},
      // The command watchdog.
      {From::enabled, Input::stale_slots, L::timeout},
      {From::holding, Input::stale_slots, L::timeout},
      {From::disabled, Input::stale_slots, L::disabled},
  };
  for (const Row& row : rows) {
    DYNAMIC_SECTION(name(row.from) << " + " << name(row.input)) {
      Driver d;
      d.bring_to(row.from);
      d.apply(row.input);
      CHECK(std::string(core::lifecycle_name(d.lifecycle())) == std::string(core::lifecycle_name(row.to)));
      CHECK(d.lifecycle() == core::lifecycle_of(d.channel.state()));
    }
  }
}

TEST_CASE("motor lifecycle: silent under the e-stop, back under it, released while silent, back disabled") {
  Driver d;
  d.bring_to(From::enabled);
  d.channel.set_estop(true);
  d.silent_slots(40);
  REQUIRE(d.lifecycle() == Lifecycle::offline);
  SECTION("answering again under the e-stop: still e-stopped, an enable is refused") {
    d.reply(protocol::MotorMode::reset);
    CHECK(d.lifecycle() == Lifecycle::estop);
    CHECK(d.channel.request_enable() == core::EnableRefusal::estop);
  }
  SECTION("released while silent, then answering: disabled, and enabling takes a request") {
    d.channel.set_estop(false);
    CHECK(d.lifecycle() == Lifecycle::offline);
    d.reply(protocol::MotorMode::reset);
    CHECK(d.lifecycle() == Lifecycle::disabled);
  }
  SECTION("silent and e-stopped, every slot still carries a stop") {
    d.now += 2 * kMs;
    CHECK(std::holds_alternative<protocol::Stop>(d.channel.command(d.now, nullptr)));
  }
}

TEST_CASE("motor lifecycle: holding is reported as enabled or timeout, with the limit action on") {
  Driver d;
  d.bring_to(From::holding);
  CHECK(d.lifecycle() == Lifecycle::enabled);
  CHECK(d.channel.status().limit_action);
  d.apply(Input::stale_slots);
  CHECK(d.lifecycle() == Lifecycle::timeout);
  CHECK(d.channel.status().limit_action);
  const auto& holding = std::get<ms::Holding>(d.channel.state());
  CHECK(holding.target == 1.0F);
  CHECK(holding.timed_out);
  d.position = 1.05F;  // back within half the margin, a while later (a jump at once would be dropped)
  d.now += 50 * kMs;
  d.reply(protocol::MotorMode::run);
  CHECK(std::holds_alternative<ms::Timeout>(d.channel.state()));
  CHECK_FALSE(d.channel.status().limit_action);
}
