// The bus loop against simulated motors, on simulated time: counts and
// states, never wall-clock timings.
#include <catch2/catch.hpp>

#include <limits>

#include "robstride/core/bus_loop.hpp"
#include "robstride/protocol/codec.hpp"
#include "robstride/sim/sim_bus.hpp"

using namespace robstride;
using core::Lifecycle;

namespace {

constexpr std::int64_t kMs = 1'000'000;

core::MotorSettings motor(std::string name, std::uint8_t id, protocol::Model model) {
  core::MotorSettings m;
  m.name = std::move(name);
  m.id = id;
  m.spec = protocol::model_spec(model);
  m.rate_hz = 500;
  m.limits = core::limits_from_ranges(m.spec.ranges);
  m.command_timeout_ms = 20;
  return m;
}

// Two simulated motors, the loop on one port, a sniffer on another.
struct Rig {
  Rig() {
    settings.name = "leg";
    settings.motors = {motor("hip", 1, protocol::Model::rs00), motor("knee", 2, protocol::Model::rs03)};
    for (const auto& m : settings.motors) {
      sim::MotorConfig config = sim::default_motor_config(m.spec.model, m.id);
      config.quirks.announce_at_boot = false;
      bus.add_motor(config);
    }
    port = bus.connect("daemon");
    sniffer = bus.connect("sniffer");
    loop = std::make_unique<core::BusLoop>(settings, *port, 0);
  }

  // Runs both sides in 50 µs steps for `ns` of simulated time.
  void run(std::int64_t ns) {
    const std::int64_t end = now + ns;
    while (now < end) {
      now += 50'000;
      bus.run_until(now);
      loop->step(now);
    }
  }

  [[nodiscard]] const core::MotorStatus& status(std::size_t i) const { return loop->channel(i).status(); }

  [[nodiscard]] std::vector<protocol::Message> sniffed_requests() const {
    std::vector<protocol::Message> out;
    std::array<can::ReceivedFrame, 64> got{};
    for (std::size_t n = sniffer->receive(got); n > 0; n = sniffer->receive(got)) {
      for (std::size_t k = 0; k < n; ++k) {
        if (protocol::guess_direction(got[k].frame, protocol::kCommonHostIds) == protocol::Direction::to_motor) {
          const auto m = protocol::decode_request(got[k].frame, protocol::model_spec(protocol::Model::rs00));
          if (m.ok()) {
            out.push_back(m.value());
          }
        }
      }
    }
    return out;
  }

  void setpoint(std::size_t motor_index, const core::Setpoint& s) const { loop->mailbox(motor_index).write(s); }

  ManualClock clock;
  sim::SimBus bus{sim::SimBusConfig{}, clock};
  core::BusSettings settings;
  std::unique_ptr<can::Port> port;
  std::unique_ptr<can::Port> sniffer;
  std::unique_ptr<core::BusLoop> loop;
  std::int64_t now = 0;
};

core::Setpoint mit(float position, float kp, float kd, std::uint64_t sequence) {
  core::Setpoint s;
  s.mode = core::ControlMode::mit;
  s.position = position;
  s.kp = kp;
  s.kd = kd;
  s.sequence = sequence;
  return s;
}

}  // namespace

TEST_CASE("disabled motors are polled with stop at their rate and report feedback") {
  Rig rig;
  rig.run(100 * kMs);
  // Slots at 0, 2, …, 100 ms (motor 0) and 1, 3, …, 99 ms (motor 1); the last
  // frame may still be on the wire.
  const auto requests = rig.sniffed_requests();
  CHECK(requests.size() >= 100);
  CHECK(requests.size() <= 101);
  CHECK(std::all_of(requests.begin(), requests.end(),
                    [](const protocol::Message& m) { return std::holds_alternative<protocol::Stop>(m); }));
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(rig.status(i).lifecycle == Lifecycle::disabled);
    CHECK(rig.status(i).replies >= 49);
    CHECK(rig.status(i).missed_in_a_row <= 1);
  }
  CHECK_FALSE(rig.bus.motor(1)->enabled());
  REQUIRE(rig.loop->snapshots().update());
  CHECK(rig.loop->snapshots().read_slot().count == 2);
  CHECK(rig.loop->snapshots().read_slot().stats.frames_sent == 101);
  CHECK(rig.loop->snapshots().read_slot().stats.overruns == 0);
}

TEST_CASE("enable, then MIT setpoints move the motor to the target") {
  Rig rig;
  rig.run(10 * kMs);
  REQUIRE(rig.loop->channel(0).request_enable());
  rig.run(10 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::enabled);
  CHECK(rig.bus.motor(1)->enabled());
  for (std::uint64_t seq = 1; seq <= 100; ++seq) {
    rig.setpoint(0, mit(1.0F, 20.0F, 1.0F, seq));
    rig.run(10 * kMs);
  }
  CHECK(rig.status(0).lifecycle == Lifecycle::enabled);
  CHECK(rig.status(0).applied_sequence == 100);
  CHECK(rig.status(0).position == Approx(1.0).margin(0.02));
  CHECK(rig.status(1).lifecycle == Lifecycle::disabled);
}

TEST_CASE("setpoints are limited on the way to the motor; a NaN setpoint is dropped") {
  Rig rig;
  rig.settings.motors[0].limits.position_max = 0.4F;
  rig.loop = std::make_unique<core::BusLoop>(rig.settings, *rig.port, rig.now);
  rig.loop->channel(0).request_enable();
  rig.run(10 * kMs);
  for (std::uint64_t seq = 1; seq <= 100; ++seq) {
    rig.setpoint(0, mit(1.0F, 20.0F, 1.0F, seq));
    rig.run(10 * kMs);
  }
  CHECK(rig.status(0).position == Approx(0.4).margin(0.02));
  CHECK(rig.status(0).clamped_setpoints == 100);
  core::Setpoint bad = mit(0.0F, 20.0F, 1.0F, 101);
  bad.torque = std::numeric_limits<float>::quiet_NaN();
  rig.setpoint(0, bad);
  rig.run(10 * kMs);
  CHECK(rig.status(0).rejected_setpoints == 1);
  CHECK(rig.status(0).applied_sequence == 100);
  CHECK(rig.status(0).position == Approx(0.4).margin(0.02));
}

TEST_CASE("no fresh setpoint within the timeout: the motor damps, and a new setpoint resumes it") {
  Rig rig;
  rig.loop->channel(0).request_enable();
  rig.run(10 * kMs);
  rig.setpoint(0, mit(0.5F, 20.0F, 1.0F, 1));
  rig.run(10 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::enabled);
  static_cast<void>(rig.sniffed_requests());  // forget the frames before the timeout
  rig.run(30 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::timeout);
  CHECK(rig.status(0).timeouts == 1);
  const auto requests = rig.sniffed_requests();
  const auto last = std::find_if(requests.rbegin(), requests.rend(), [](const protocol::Message& m) {
    return std::holds_alternative<protocol::MitCommand>(m);
  });
  REQUIRE(last != requests.rend());
  CHECK(std::get<protocol::MitCommand>(*last).kp == 0.0F);
  CHECK(std::get<protocol::MitCommand>(*last).kd == Approx(1.0).margin(0.01));
  rig.setpoint(0, mit(0.5F, 20.0F, 1.0F, 2));
  rig.run(4 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::enabled);
}

TEST_CASE("a silent motor goes offline after three missed replies and comes back by itself, disabled") {
  Rig rig;
  rig.loop->channel(1).request_enable();
  rig.run(10 * kMs);
  rig.bus.motor(2)->set_silent(true);
  rig.run(10 * kMs);
  CHECK(rig.status(1).lifecycle == Lifecycle::offline);
  CHECK(rig.status(1).missed_replies >= 3);
  CHECK(rig.status(0).lifecycle == Lifecycle::disabled);
  rig.bus.motor(2)->set_silent(false);
  rig.run(10 * kMs);
  CHECK(rig.status(1).lifecycle == Lifecycle::disabled);
}

TEST_CASE("a fault latches until cleared, and the clear reaches the motor") {
  Rig rig;
  rig.loop->channel(0).request_enable();
  rig.run(10 * kMs);
  rig.bus.post([](sim::SimBus& b, std::int64_t t) { b.motor(1)->inject_fault(sim::InjectedFault::encoder, t); });
  rig.run(10 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::fault);
  CHECK(rig.status(0).fault_word != 0);
  CHECK_FALSE(rig.loop->channel(0).request_enable());
  rig.run(10 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::fault);
  rig.loop->channel(0).clear_fault();
  rig.run(10 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::disabled);
  CHECK(rig.bus.motor(1)->fault_word() == 0);
}

TEST_CASE("e-stop stops every motor and holds until released") {
  Rig rig;
  rig.loop->channel(0).request_enable();
  rig.loop->channel(1).request_enable();
  rig.run(10 * kMs);
  rig.loop->set_estop(true);
  rig.run(10 * kMs);
  CHECK_FALSE(rig.bus.motor(1)->enabled());
  CHECK_FALSE(rig.bus.motor(2)->enabled());
  CHECK(rig.status(0).lifecycle == Lifecycle::estop);
  CHECK_FALSE(rig.loop->channel(0).request_enable());
  rig.loop->set_estop(false);
  CHECK(rig.status(0).lifecycle == Lifecycle::disabled);
}

TEST_CASE("a motor that drops to reset by itself is reported disabled, not re-enabled") {
  Rig rig;
  rig.loop->channel(0).request_enable();
  rig.run(10 * kMs);
  rig.bus.post([](sim::SimBus& b, std::int64_t t) { b.motor(1)->power_cycle(t); });
  rig.run(10 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::disabled);
  CHECK_FALSE(rig.bus.motor(1)->enabled());
}

TEST_CASE("position, velocity and current motors refuse to enable until the mode switch exists") {
  core::MotorSettings m = motor("wrist", 3, protocol::Model::rs00);
  m.mode = core::ControlMode::position;
  core::MotorChannel channel(m, 0xFD);
  CHECK_FALSE(channel.request_enable());
  CHECK(channel.status().lifecycle == Lifecycle::disabled);
}
