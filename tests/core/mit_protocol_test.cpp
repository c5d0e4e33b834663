// SPDX-License-Identifier: Apache-2.0
// A bus that mixes a private-protocol motor (hip) with one on the MIT protocol (knee): the daemon
// does for the knee what it does for the hip, in 11-bit frames, and refuses what the MIT protocol
// cannot do instead of sending something else.
#include <catch2/catch.hpp>

#include <cmath>

#include "robstride/protocol/firmware.hpp"
#include "robstride/protocol/mit.hpp"
#include "robstride/protocol/parameters.hpp"
#include "sim_rig.hpp"

using namespace robstride;
using core::AdminDetail;
using core::AdminOp;
using core::AdminStatus;
using core::Lifecycle;
using rig::kMs;
namespace mit = protocol::mit;
namespace index = protocol::param_index;

namespace {

constexpr std::uint8_t kKneeId = 2;
constexpr std::size_t kKnee = 1;

std::vector<core::MotorSettings> mixed(core::ControlMode knee_mode = core::ControlMode::mit) {
  auto knee = rig::mit_protocol_motor("knee", kKneeId, protocol::Model::rs03);
  knee.mode = knee_mode;
  return {rig::motor("hip", 1, protocol::Model::rs00), knee};
}

// The frames the daemon sent to the knee since the last call: every one must be an MIT-protocol frame.
std::vector<mit::Message> knee_frames(rig::Rig& rig) {
  std::vector<mit::Message> out;
  std::array<can::ReceivedFrame, 64> got{};
  const auto ranges = protocol::manual_ranges(protocol::Model::rs03);
  for (std::size_t n = rig.sniffer->receive(got); n > 0; n = rig.sniffer->receive(got)) {
    for (std::size_t k = 0; k < n; ++k) {
      const protocol::CanFrame& f = got[k].frame;
      if (f.extended) {
        CHECK(protocol::motor_id_of(f, protocol::Direction::to_motor) != kKneeId);
        continue;
      }
      if ((f.id & 0xFFU) != kKneeId) {
        continue;  // the knee's status replies, from the host id
      }
      const auto decoded = mit::decode_request(f, ranges);
      if (decoded.ok()) {
        out.push_back(decoded.value());
      }
    }
  }
  return out;
}

template <typename T>
std::vector<T> all_of(const std::vector<mit::Message>& frames) {
  std::vector<T> out;
  for (const auto& m : frames) {
    if (const auto* t = std::get_if<T>(&m)) {
      out.push_back(*t);
    }
  }
  return out;
}

// Enables the knee and streams `count` setpoints, `make(sequence)`, one every 10 ms; what the knee was
// sent before the stream is forgotten.
template <typename Make>
void enable_and_stream(rig::Rig& rig, std::uint64_t count, Make make) {
  REQUIRE(rig.simple(AdminOp::enable, kKnee)->status == AdminStatus::ok);
  knee_frames(rig);
  for (std::uint64_t seq = 1; seq <= count; ++seq) {
    rig.setpoint(kKnee, make(seq));
    rig.run(10 * kMs);
  }
}

core::AdminRequest set_protocol_request(std::uint8_t motor, protocol::Protocol to) {
  core::AdminRequest r;
  r.op = AdminOp::set_protocol;
  r.motor = motor;
  r.protocol = to;
  return r;
}

// An 11-bit frame from another node on the bus.
protocol::CanFrame standard_frame(std::uint32_t id, std::array<std::uint8_t, 8> data) {
  protocol::CanFrame f;
  f.id = id;
  f.extended = false;
  f.data = data;
  return f;
}

std::size_t wrong_protocol_events(const rig::Rig& rig, std::uint8_t motor) {
  return static_cast<std::size_t>(std::count_if(rig.events.begin(), rig.events.end(), [motor](const auto& e) {
    return e.motor == motor && e.event.reason == core::Reason::wrong_protocol;
  }));
}

core::AdminRequest param_request(AdminOp op, std::uint16_t param, double value = 0) {
  core::AdminRequest r;
  r.op = op;
  r.motor = kKnee;
  r.param = param;
  r.value = value;
  return r;
}

}  // namespace

TEST_CASE("an MIT-protocol motor is configured, with its watchdog written and read back") {
  rig::Rig rig(mixed());
  REQUIRE(rig.ready());
  const sim::Motor& knee = *rig.bus.motor(kKneeId);
  REQUIRE(knee.protocol_in_use() == protocol::Protocol::mit);
  CHECK(knee.parameters().get(index::can_timeout) ==
        Approx(std::round(protocol::can_timeout_ticks(rig.settings.motors[kKnee].motor_can_timeout_ms))));
  CHECK(rig.status(kKnee).lifecycle == Lifecycle::disabled);
  CHECK(rig.status(kKnee).replies > 0);
  CHECK(rig.status(kKnee).missed_replies == 0);
  CHECK(rig.loop->stats().not_bridged == 0);
  CHECK_FALSE(knee_frames(rig).empty());
}

TEST_CASE("MIT mode on the MIT protocol: enable, setpoints move the motor, the envelope clamps every frame") {
  auto motors = mixed();
  motors[kKnee].limits.torque = 2.0F;
  rig::Rig rig(motors);
  REQUIRE(rig.ready());
  enable_and_stream(rig, 100, [](std::uint64_t seq) {
    auto s = rig::mit(1.0F, 40.0F, 2.0F, seq);
    s.torque = 50.0F;  // far past the 2 N·m limit
    return s;
  });
  CHECK(rig.bus.motor(kKneeId)->enabled());
  CHECK(rig.status(kKnee).applied_sequence == 100);
  CHECK(rig.status(kKnee).position == Approx(1.0).margin(0.05));
  const auto dynamic = all_of<mit::Dynamic>(knee_frames(rig));
  REQUIRE(dynamic.size() > 50);
  for (const auto& d : dynamic) {
    CHECK(d.torque <= 2.0F + 0.05F);
  }
  REQUIRE(rig.simple(AdminOp::disable, kKnee)->status == AdminStatus::ok);
  CHECK_FALSE(rig.bus.motor(kKneeId)->enabled());
}

TEST_CASE("position mode on the MIT protocol streams command 10 with the velocity limit") {
  auto motors = mixed(core::ControlMode::position);
  motors[kKnee].limits.velocity = 4.0F;
  rig::Rig rig(motors);
  REQUIRE(rig.ready());
  CHECK(rig.bus.motor(kKneeId)->parameters().get(index::run_mode) == protocol::run_mode::csp);
  enable_and_stream(rig, 150, [](std::uint64_t seq) { return rig::position(0.8F, seq); });
  CHECK(rig.status(kKnee).lifecycle == Lifecycle::enabled);
  CHECK(rig.status(kKnee).position == Approx(0.8).margin(0.05));
  const auto commands = all_of<mit::PositionCommand>(knee_frames(rig));
  REQUIRE(commands.size() > 50);
  for (const auto& c : commands) {
    CHECK(c.speed > 0.0F);
    CHECK(c.speed <= 4.0F);
  }
  CHECK(commands.back().position == Approx(0.8F));
}

TEST_CASE("velocity mode on the MIT protocol: command 11, and a timeout sends speed 0") {
  rig::Rig rig(mixed(core::ControlMode::velocity));
  REQUIRE(rig.ready());
  enable_and_stream(rig, 50, [](std::uint64_t seq) { return rig::velocity(2.0F, seq); });
  CHECK(rig.status(kKnee).velocity == Approx(2.0).margin(0.3));
  const auto running = all_of<mit::VelocityCommand>(knee_frames(rig));
  REQUIRE_FALSE(running.empty());
  CHECK(running.back().velocity == Approx(2.0F));
  CHECK(running.back().current_limit > 0.0F);
  rig.run(100 * kMs);  // no setpoint: past the 20 ms command timeout
  CHECK(rig.status(kKnee).lifecycle == Lifecycle::timeout);
  const auto stopped = all_of<mit::VelocityCommand>(knee_frames(rig));
  REQUIRE_FALSE(stopped.empty());
  CHECK(stopped.back().velocity == 0.0F);
}

TEST_CASE("a mode switch on the MIT protocol goes through command 6 and is read back") {
  rig::Rig rig(mixed());
  REQUIRE(rig.ready());
  enable_and_stream(rig, 30, [](std::uint64_t seq) { return rig::velocity(1.0F, seq); });
  CHECK(rig.status(kKnee).lifecycle == Lifecycle::enabled);
  CHECK(rig.status(kKnee).run_mode == protocol::run_mode::velocity);
  const auto switches = all_of<mit::SetRunMode>(knee_frames(rig));
  REQUIRE(switches.size() == 1);
  CHECK(switches[0].mode == mit::RunMode::velocity);
}

TEST_CASE("parameters on the MIT protocol: read, write with verify and store") {
  rig::Rig rig(mixed());
  REQUIRE(rig.ready());
  const auto read = rig.request(param_request(AdminOp::read_param, 0x701E));  // loc_kp
  REQUIRE(read);
  CHECK(read->status == AdminStatus::ok);
  CHECK(read->value == Approx(60.0));
  auto write = param_request(AdminOp::write_param, 0x701E, 35.5);
  write.verify = true;
  write.store = true;
  const auto written = rig.request(write);
  REQUIRE(written);
  CHECK(written->status == AdminStatus::ok);
  CHECK(written->verified);
  CHECK(rig.bus.motor(kKneeId)->parameters().flash_value(0x701E) == Approx(35.5));
  const auto frames = knee_frames(rig);
  CHECK(all_of<mit::Save>(frames).size() == 1);
}

TEST_CASE("a write the MIT motor drops is not reported as done") {
  rig::Rig rig(mixed());
  REQUIRE(rig.ready());
  rig.bus.post([](sim::SimBus& b, std::int64_t) { b.motor(kKneeId)->set_deaf_to_parameters(true); });
  auto write = param_request(AdminOp::write_param, 0x701E, 12.0);
  write.verify = true;
  const auto r = rig.request(write);
  REQUIRE(r);
  CHECK(r->status == AdminStatus::timeout);
  CHECK_FALSE(r->verified);
}

TEST_CASE("zero on the MIT protocol, and refused in position mode, which ignores it") {
  rig::Rig rig(mixed());
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, kKnee)->status == AdminStatus::ok);
  rig.setpoint(kKnee, rig::mit(1.0F, 40.0F, 2.0F, 1));
  rig.run(300 * kMs);
  REQUIRE(rig.simple(AdminOp::disable, kKnee)->status == AdminStatus::ok);
  REQUIRE(rig.status(kKnee).position > 0.2F);
  CHECK(rig.simple(AdminOp::zero, kKnee)->status == AdminStatus::ok);
  rig.run(10 * kMs);
  CHECK(rig.status(kKnee).position == Approx(0.0).margin(0.01));

  core::AdminRequest to_position;
  to_position.op = AdminOp::set_mode;
  to_position.motor = kKnee;
  to_position.mode = core::ControlMode::position;
  REQUIRE(rig.request(to_position)->status == AdminStatus::ok);
  const auto refused = rig.simple(AdminOp::zero, kKnee);
  REQUIRE(refused);
  CHECK(refused->status == AdminStatus::rejected);
  CHECK(refused->detail == AdminDetail::zero_in_position_mode);
  CHECK(all_of<mit::SetZero>(knee_frames(rig)).size() == 1);
}

TEST_CASE("a fault on the MIT protocol latches with its fault word, and clears") {
  rig::Rig rig(mixed());
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, kKnee)->status == AdminStatus::ok);
  rig.bus.post([](sim::SimBus& b, std::int64_t t) { b.motor(kKneeId)->inject_fault(sim::InjectedFault::encoder, t); });
  rig.run(20 * kMs);
  CHECK(rig.status(kKnee).lifecycle == Lifecycle::fault);
  CHECK(rig.status(kKnee).fault_word == rig.bus.motor(kKneeId)->fault_word());
  CHECK(rig.status(kKnee).fault_word != 0);
  CHECK(rig.simple(AdminOp::enable, kKnee)->detail == AdminDetail::motor_fault);
  CHECK(rig.simple(AdminOp::clear_fault, kKnee)->status == AdminStatus::ok);
  CHECK(rig.status(kKnee).lifecycle == Lifecycle::disabled);
  CHECK(rig.bus.motor(kKneeId)->fault_word() == 0);
}

TEST_CASE("what the MIT protocol lacks is refused with the way out, and nothing is sent for it") {
  rig::Rig rig(mixed());
  REQUIRE(rig.ready());
  knee_frames(rig);
  for (const AdminOp op : {AdminOp::version, AdminOp::set_id}) {
    auto request = rig::Rig::set_id_request(kKnee, 9);
    request.op = op;
    const auto r = rig.request(request);
    REQUIRE(r);
    CHECK(r->status == AdminStatus::rejected);
    CHECK(r->detail == AdminDetail::not_in_mit_protocol);
  }
  CHECK(std::string(core::admin_detail_text(AdminDetail::not_in_mit_protocol)).find("set-protocol") !=
        std::string::npos);
  core::AdminRequest to_current;
  to_current.op = AdminOp::set_mode;
  to_current.motor = kKnee;
  to_current.mode = core::ControlMode::current;
  CHECK(rig.request(to_current)->detail == AdminDetail::not_in_mit_protocol);

  REQUIRE(rig.simple(AdminOp::enable, kKnee)->status == AdminStatus::ok);
  core::Setpoint current;
  current.mode = core::ControlMode::current;
  current.current = 5.0F;
  current.sequence = 1;
  rig.setpoint(kKnee, current);
  rig.run(5 * kMs);
  CHECK(rig.status(kKnee).rejected_setpoints == 1);
  CHECK(rig.status(kKnee).lifecycle == Lifecycle::enabled);
  CHECK(rig.status(kKnee).run_mode == protocol::run_mode::operation_control);
  CHECK(rig.loop->stats().not_bridged == 0);
}

TEST_CASE("a silent MIT-protocol motor goes offline, is polled with stop, and comes back disabled") {
  rig::Rig rig(mixed());
  REQUIRE(rig.ready());
  rig.bus.post([](sim::SimBus& b, std::int64_t) { b.motor(kKneeId)->set_silent(true); });
  rig.run(100 * kMs);
  CHECK(rig.status(kKnee).lifecycle == Lifecycle::offline);
  knee_frames(rig);
  rig.run(20 * kMs);
  const auto polls = knee_frames(rig);
  REQUIRE_FALSE(polls.empty());
  CHECK(all_of<mit::Stop>(polls).size() == polls.size());
  rig.bus.post([](sim::SimBus& b, std::int64_t) { b.motor(kKneeId)->set_silent(false); });
  rig.run(100 * kMs);
  CHECK(rig.status(kKnee).lifecycle == Lifecycle::disabled);
  CHECK(rig.ready());
}

TEST_CASE("a scan finds motors in both protocols and says which each speaks") {
  rig::Rig rig(mixed());
  REQUIRE(rig.ready());
  core::AdminRequest scan;
  scan.op = AdminOp::scan;
  scan.scan_first = 1;
  scan.scan_last = 4;
  const auto both = rig.request(scan);
  REQUIRE(both);
  CHECK(both->status == AdminStatus::ok);
  REQUIRE(both->found_count == 2);
  CHECK(both->found[0].id == 1);
  CHECK(both->found[0].protocol == protocol::Protocol::private_can);
  CHECK(both->found[1].id == kKneeId);
  CHECK(both->found[1].protocol == protocol::Protocol::mit);
  CHECK(both->to_probe == 8);

  scan.scan_protocols = core::ScanProtocols::private_only;
  const auto private_only = rig.request(scan);
  REQUIRE(private_only->found_count == 1);
  CHECK(private_only->found[0].id == 1);
  CHECK(private_only->to_probe == 4);
}

TEST_CASE("set-protocol switches a disabled motor at its next power cycle, and says how to come back") {
  rig::Rig rig(mixed());
  REQUIRE(rig.ready());
  auto to_mit = set_protocol_request(0, protocol::Protocol::mit);
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  CHECK(rig.request(to_mit)->detail == AdminDetail::motor_enabled);
  REQUIRE(rig.simple(AdminOp::disable, 0)->status == AdminStatus::ok);
  const auto r = rig.request(to_mit);
  REQUIRE(r);
  CHECK(r->status == AdminStatus::ok);
  CHECK_THAT(core::describe(*r, "hip"), Catch::Contains("MIT protocol after its next power cycle") &&
                                            Catch::Contains("robstridectl set-protocol hip private --confirm"));
  CHECK(rig.bus.motor(1)->protocol_in_use() == protocol::Protocol::private_can);
  CHECK(rig.status(0).lifecycle == Lifecycle::disabled);

  to_mit.protocol = protocol::Protocol::canopen;
  CHECK(rig.request(to_mit)->detail == AdminDetail::invalid_value);
}

TEST_CASE("a motor that answers in the other protocol is named, not driven") {
  rig::Rig rig(mixed());
  REQUIRE(rig.ready());
  REQUIRE(rig.request(set_protocol_request(0, protocol::Protocol::mit))->status == AdminStatus::ok);
  rig.bus.post([](sim::SimBus& b, std::int64_t t) { b.motor(1)->power_cycle(t); });
  rig.events.clear();
  rig.run(500 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::offline);
  CHECK(rig.status(0).answers_other_protocol);
  CHECK(wrong_protocol_events(rig, 0) == 1);  // once, not on every probe
  const auto it = std::find_if(rig.events.begin(), rig.events.end(), [](const core::BusMotorEvent& e) {
    return e.event.reason == core::Reason::wrong_protocol;
  });
  REQUIRE(it != rig.events.end());
  CHECK_THAT(core::describe(it->event),
             Catch::Contains("answers in the MIT protocol") && Catch::Contains("set protocol: mit"));
  CHECK(rig.status(1).lifecycle == Lifecycle::disabled);  // the knee, an MIT motor all along, is not disturbed

  // And the other way: a knee configured for MIT that came back on the private protocol.
  auto motors = mixed();
  rig::Rig wrong(motors, [](sim::MotorConfig& c) { c.protocol = protocol::Protocol::private_can; });
  wrong.run(500 * kMs);
  CHECK(wrong.status(kKnee).lifecycle == Lifecycle::offline);
  CHECK(wrong.status(kKnee).answers_other_protocol);
  CHECK(wrong.status(kKnee).replies == 0);  // its private answers never count as the MIT motor's
}

TEST_CASE("an 11-bit look-alike of a private motor's answer is taken neither as its read-back nor as its voice") {
  rig::Rig rig(mixed());
  REQUIRE(rig.ready());
  // The hip stops answering reads; another node answers for it, in the MIT protocol, with run_mode 2.
  rig.bus.post([](sim::SimBus& b, std::int64_t) { b.motor(1)->set_deaf_to_parameters(true); });
  const auto forged = standard_frame(0x301, {0x05, 0x70, 0, 0, 2, 0, 0, 0});
  rig.events.clear();
  auto hip_read = param_request(AdminOp::read_param, protocol::param_index::run_mode);
  hip_read.motor = 0;
  rig.on_step = [&rig, &forged] { rig.sniffer->send(forged); };
  const auto hip = rig.request(hip_read);
  rig.on_step = {};
  REQUIRE(hip);
  CHECK(hip->status == AdminStatus::timeout);
  CHECK(hip->value != 2.0);
  CHECK_FALSE(rig.status(0).answers_other_protocol);  // it answers its polls: the look-alike is not its voice
  CHECK(wrong_protocol_events(rig, 0) == 0);
}

TEST_CASE("with another 11-bit node on the bus the daemon sends no MIT probe unasked") {
  rig::Rig rig(mixed());
  REQUIRE(rig.ready());
  // Another controller commanding an 11-bit motor (Damiao's position mode, 0x100 | id) at the hip's id:
  // that motor might read 0x300 | id as a command too. Other ids do not pass the port's filters.
  REQUIRE(rig.sniffer->send(standard_frame(0x101, {1, 2, 3, 4, 5, 6, 7, 8})) == can::SendStatus::sent);
  rig.run(kMs);
  REQUIRE(rig.request(set_protocol_request(0, protocol::Protocol::mit))->status == AdminStatus::ok);
  rig.bus.post([](sim::SimBus& b, std::int64_t t) { b.motor(1)->power_cycle(t); });
  knee_frames(rig);
  std::size_t probes = 0;
  rig.on_step = [&rig, &probes] {
    std::array<can::ReceivedFrame, 64> got{};
    for (std::size_t n = rig.sniffer->receive(got); n > 0; n = rig.sniffer->receive(got)) {
      probes += static_cast<std::size_t>(
          std::count_if(got.begin(), got.begin() + static_cast<std::ptrdiff_t>(n),
                        [](const can::ReceivedFrame& f) { return !f.frame.extended && f.frame.id == 0x301; }));
    }
  };
  rig.run(1000 * kMs);
  rig.on_step = {};
  CHECK(rig.status(0).lifecycle == Lifecycle::offline);
  CHECK(probes == 0);
  CHECK_FALSE(rig.status(0).answers_other_protocol);
}
