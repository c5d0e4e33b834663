// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>
#include <future>
#include <sstream>

#include "calibrate_command.hpp"
#include "direct_link.hpp"
#include "direct_ops.hpp"
#include "direct_requester.hpp"
#include "robstride/can/forwarding_port.hpp"
#include "robstride/clock/clock.hpp"
#include "robstride/dds/wire.hpp"
#include "robstride/protocol/codec.hpp"
#include "robstride/sim/sim_bus.hpp"

namespace {

namespace rp = robstride::protocol;
namespace rs = robstride::sim;
namespace core = robstride::core;
using robstridectl::DirectLink;
using robstridectl::DirectOps;
using robstridectl::DirectProtocol;
using robstridectl::DirectTarget;

std::unique_ptr<robstride::can::Port> connect_two_motors(rs::SimBus& bus) {
  bus.add_motor(rs::default_motor_config(rp::Model::rs00, 1));
  bus.add_motor(rs::default_motor_config(rp::Model::rs00, 2));
  auto mit = rs::default_motor_config(rp::Model::rs00, 3);
  mit.protocol = rp::Protocol::mit;
  bus.add_motor(mit);
  return bus.connect("robstridectl");
}

// Three simulated motors running on their own thread (1 and 2 on the private protocol, 3 on the
// MIT one), and robstridectl's end of the bus.
struct Bench {
  Bench() { bus.start(); }
  Bench(const Bench&) = delete;
  Bench& operator=(const Bench&) = delete;
  Bench(Bench&&) = delete;
  Bench& operator=(Bench&&) = delete;
  ~Bench() { bus.stop(); }

  // Reads the simulation on its own thread.
  template <typename Read>
  auto on_sim(Read read) {
    std::promise<decltype(read(std::declval<rs::SimBus&>()))> answer;
    auto future = answer.get_future();
    bus.post([&](rs::SimBus& b, std::int64_t) { answer.set_value(read(b)); });
    return future.get();
  }

  robstride::MonotonicClock clock;
  rs::SimBus bus{rs::SimBusConfig{}, clock};
  std::unique_ptr<robstride::can::Port> port{connect_two_motors(bus)};
  DirectLink link{*port, rp::model_spec(rp::Model::rs00), std::chrono::milliseconds(50)};
};

// robstridectl's end of the bus, losing the first device-id answer that follows a set-id: the
// motor moves, but its answer never reaches the tool.
class SetIdAnswerLosingPort final : public robstride::can::ForwardingPort {
 public:
  using ForwardingPort::ForwardingPort;
  robstride::can::SendStatus send(const rp::CanFrame& frame) noexcept override {
    const auto request = rp::decode_request(frame, rp::model_spec(rp::Model::rs00));
    set_id_sent = set_id_sent || (request && std::holds_alternative<rp::SetCanId>(*request));
    return inner().send(frame);
  }
  std::size_t receive(std::span<robstride::can::ReceivedFrame> out) noexcept override {
    const std::size_t n = inner().receive(out);
    std::size_t kept = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const auto reply = rp::decode_reply(out[i].frame, rp::model_spec(rp::Model::rs00));
      if (set_id_sent && answers_lost == 0 && reply && std::holds_alternative<rp::DeviceIdReply>(*reply)) {
        ++answers_lost;
        continue;
      }
      out[kept++] = out[i];
    }
    return kept;
  }

  bool set_id_sent = false;
  int answers_lost = 0;
};

}  // namespace

TEST_CASE("a write is verified by reading it back and stored to flash") {
  Bench bench;
  DirectOps ops(bench.link, DirectTarget{1, 0xFD});
  const auto r = ops.write_param(rp::param_index::loc_kp, 12.5, true, true);
  CHECK(r.status == core::AdminStatus::ok);
  CHECK(r.verified);
  CHECK(r.value == Approx(12.5));
  CHECK(bench.on_sim([](rs::SimBus& b) { return b.motor(1)->parameters().flash_value(rp::param_index::loc_kp); }) ==
        Approx(12.5));
  CHECK(core::describe(r, "1") == "param set 1: ok: loc_kp (0x701E) = 12.5, read back, stored to flash");
}

TEST_CASE("a value outside the parameter's range is refused before anything is sent") {
  Bench bench;
  DirectOps ops(bench.link, DirectTarget{1, 0xFD});
  const auto r = ops.write_param(rp::param_index::limit_spd, 1e6, true, false);
  CHECK(r.status == core::AdminStatus::rejected);
  CHECK(r.detail == core::AdminDetail::invalid_value);
  CHECK(bench.link.frames_sent() == 0);
  // The refusal gives the value and the range that applies to this motor's model.
  CHECK_THAT(core::describe(r, "1"), Catch::Contains("limit_spd (0x7017)") &&
                                         Catch::Contains(": 1000000 value is outside") &&
                                         Catch::Contains("(range 0 .. "));
}

TEST_CASE("a motor that does not answer times out after three sends") {
  Bench bench;
  DirectOps ops(bench.link, DirectTarget{9, 0xFD});
  const auto r = ops.read_param(rp::param_index::loc_kp);
  CHECK(r.status == core::AdminStatus::timeout);
  CHECK(r.detail == core::AdminDetail::no_reply);
  CHECK(bench.link.frames_sent() == 3);
}

TEST_CASE("zero stops a running motor first, then sets zero_sta to -pi..pi") {
  Bench bench;
  DirectOps ops(bench.link, DirectTarget{1, 0xFD});
  REQUIRE(ops.enable().status == core::AdminStatus::ok);
  REQUIRE(bench.on_sim([](rs::SimBus& b) { return b.motor(1)->enabled(); }));
  const auto r = ops.zero(false);
  CHECK(r.status == core::AdminStatus::ok);
  CHECK(r.stopped_first);  // and says so
  CHECK_THAT(core::describe(r, "1"), Catch::Contains("the motor was stopped (disabled) first"));
  CHECK_FALSE(bench.on_sim([](rs::SimBus& b) { return b.motor(1)->enabled(); }));
  CHECK(bench.on_sim([](rs::SimBus& b) { return b.motor(1)->parameters().get(rp::param_index::zero_sta); }) == 1);
}

TEST_CASE("a mode switch on an enabled motor stops it first, so the firmware takes the write") {
  Bench bench;
  DirectOps ops(bench.link, DirectTarget{2, 0xFD});
  REQUIRE(ops.enable().status == core::AdminStatus::ok);
  const auto r = ops.set_mode(core::ControlMode::position);
  CHECK(r.status == core::AdminStatus::ok);
  CHECK(bench.on_sim([](rs::SimBus& b) { return b.motor(2)->parameters().get(rp::param_index::run_mode); }) == 5);
}

TEST_CASE("a scan finds every motor once, in id order, with the host id it answered") {
  Bench bench;
  DirectOps ops(bench.link, DirectTarget{1, 0xFD});
  const std::array<std::uint8_t, 2> hosts{0xAA, 0xFD};
  int progress = 0;
  const auto r = ops.scan(1, 4, hosts, core::ScanProtocols::private_only, std::chrono::milliseconds(10),
                          [&](const core::AdminResult&) { ++progress; });
  CHECK(r.status == core::AdminStatus::ok);
  REQUIRE(r.found_count == 2);
  CHECK(r.found[0].id == 1);
  CHECK(r.found[1].id == 2);
  CHECK(progress == 4);
}

TEST_CASE("a scan in both protocols says which one each motor speaks") {
  Bench bench;
  DirectOps ops(bench.link, DirectTarget{1, 0xFD});
  const std::array<std::uint8_t, 1> hosts{0xFD};
  const auto r = ops.scan(1, 4, hosts, core::ScanProtocols::both, std::chrono::milliseconds(10), {});
  REQUIRE(r.found_count == 3);
  CHECK(r.found[0].protocol == rp::Protocol::private_can);
  CHECK(r.found[1].protocol == rp::Protocol::private_can);
  CHECK(r.found[2].id == 3);
  CHECK(r.found[2].protocol == rp::Protocol::mit);
  const auto mit_only = ops.scan(1, 4, hosts, core::ScanProtocols::mit_only, std::chrono::milliseconds(10), {});
  REQUIRE(mit_only.found_count == 1);
  CHECK(mit_only.found[0].id == 3);
}

TEST_CASE("set-protocol takes effect at the power cycle, and the motor is driven in its new protocol") {
  Bench bench;
  DirectOps ops(bench.link, DirectTarget{2, 0xFD});
  core::AdminRequest to_mit;
  to_mit.op = core::AdminOp::set_protocol;
  to_mit.protocol = rp::Protocol::mit;
  const auto r = ops.run(to_mit);
  CHECK(r.status == core::AdminStatus::ok);
  CHECK(r.stopped_first);
  CHECK_THAT(core::describe(r, "2"), Catch::Contains("after its next power cycle") &&
                                         Catch::Contains("set protocol: mit") &&
                                         Catch::Contains("robstridectl set-protocol 2 private --confirm"));
  CHECK(bench.on_sim([](rs::SimBus& b) { return b.motor(2)->protocol_in_use(); }) == rp::Protocol::private_can);
  CHECK(ops.read_param(rp::param_index::loc_kp).status == core::AdminStatus::ok);  // still private until then
  bench.on_sim([](rs::SimBus& b) {
    b.motor(2)->power_cycle(0);
    return 0;
  });
  CHECK(ops.read_param(rp::param_index::loc_kp).status == core::AdminStatus::timeout);

  DirectLink mit_link{*bench.port, rp::model_spec(rp::Model::rs00), std::chrono::milliseconds(50),
                      DirectProtocol{rp::Protocol::mit, 0xFD}};
  DirectOps mit(mit_link, DirectTarget{2, 0xFD});
  const auto written = mit.write_param(rp::param_index::loc_kp, 21.0, true, false);
  CHECK(written.status == core::AdminStatus::ok);
  CHECK(written.verified);
  CHECK(mit.run(core::AdminRequest{.op = core::AdminOp::version}).detail == core::AdminDetail::not_in_mit_protocol);
  core::AdminRequest back;
  back.op = core::AdminOp::set_protocol;
  back.protocol = rp::Protocol::private_can;
  CHECK(mit.run(back).status == core::AdminStatus::ok);
  CHECK(bench.on_sim([](rs::SimBus& b) {
    b.motor(2)->power_cycle(0);
    return b.motor(2)->protocol_in_use();
  }) == rp::Protocol::private_can);
}

TEST_CASE("direct mode names motors by CAN id") {
  using robstridectl::DirectRequester;
  CHECK(DirectRequester::parse_motor_id("5") == 5);
  CHECK(DirectRequester::parse_motor_id("0x7F") == 127);
  CHECK(DirectRequester::parse_motor_id("can0:12") == 12);
  CHECK_FALSE(DirectRequester::parse_motor_id("shoulder"));
  CHECK_FALSE(DirectRequester::parse_motor_id("0"));
  CHECK_FALSE(DirectRequester::parse_motor_id("128"));
  CHECK_FALSE(DirectRequester::parse_motor_id("5x"));
}

TEST_CASE("direct mode refuses a motor name, saying what it takes, and sends nothing") {
  Bench bench;
  robstridectl::DirectRequester bus(bench.link, "can0", 0xFD, false);
  robstride::dds::msg::Request r{};
  r.op = robstride::dds::wire::to_wire(core::AdminOp::enable);
  robstride::dds::set_text(r.motor, std::string("shoulder"));
  const auto refused = bus.ask(r);
  REQUIRE(refused);
  CHECK(refused->status == core::AdminStatus::rejected);
  const std::string expected = "direct mode names a motor by its CAN id (1..127) or can0:ID, not 'shoulder'";
  CHECK_THAT(refused->message, Catch::Contains("enable: " + expected));

  robstridectl::CalibrateOptions options;
  options.motor = "shoulder";
  options.confirm = true;
  std::ostringstream out;
  std::ostringstream err;
  CHECK(robstridectl::run_direct_calibrate(bus, options, out, err) == robstridectl::kExitUsage);
  CHECK(err.str() == "robstridectl: calibrate: " + expected + "\n");
  CHECK(bench.link.frames_sent() == 0);
}

TEST_CASE(
    "robstridectl --direct runs the daemon's parameter policy: canTimeout and loc_ref only behind the flag that names "
    "it") {
  Bench bench;
  std::string motor = "1";
  robstride::dds::msg::Request r{};
  r.op = robstride::dds::wire::to_wire(core::AdminOp::write_param);
  robstride::dds::set_text(r.motor, motor);
  r.param = rp::param_index::can_timeout;
  r.value = 4000;
  robstridectl::DirectRequester unguarded(bench.link, "sim", 0xFD, true);
  REQUIRE(unguarded.ask(r)->status == core::AdminStatus::ok);
  const double before =
      bench.on_sim([](rs::SimBus& b) { return b.motor(1)->parameters().get(rp::param_index::can_timeout); });
  REQUIRE(before == 4000);
  r.value = 0;
  robstridectl::DirectRequester guarded(bench.link, "sim", 0xFD, false);
  const auto refused = guarded.ask(r);
  REQUIRE(refused);
  CHECK(refused->status == core::AdminStatus::rejected);
  CHECK_THAT(refused->message, Catch::Contains("canTimeout (0x7028) is not writable here") &&
                                   Catch::Contains("--disable-owned-param-guard writes it anyway"));
  r.param = rp::param_index::loc_ref;
  r.value = 100;
  CHECK(guarded.ask(r)->status == core::AdminStatus::rejected);
  CHECK(bench.on_sim([](rs::SimBus& b) { return b.motor(1)->parameters().get(rp::param_index::can_timeout); }) ==
        before);
  r.param = rp::param_index::can_timeout;
  r.value = 0;
  CHECK(unguarded.ask(r)->status == core::AdminStatus::ok);
  CHECK(bench.on_sim([](rs::SimBus& b) { return b.motor(1)->parameters().get(rp::param_index::can_timeout); }) == 0);
}

TEST_CASE("a zero-frame parameter written directly stops the motor first: its zero must not move under it") {
  Bench bench;
  DirectOps ops(bench.link, DirectTarget{1, 0xFD});
  REQUIRE(ops.enable().status == core::AdminStatus::ok);
  const auto r = ops.write_param(rp::param_index::add_offset, 0.25, true, false);
  CHECK(r.status == core::AdminStatus::ok);
  CHECK(r.verified);
  CHECK(r.stopped_first);
  CHECK_FALSE(ops.read_param(rp::param_index::add_offset).stopped_first);
  CHECK_FALSE(bench.on_sim([](rs::SimBus& b) { return b.motor(1)->enabled(); }));
}

TEST_CASE("a direct set-id refuses an id another motor answers at, and follows the motor to a free one") {
  Bench bench;
  DirectOps ops(bench.link, DirectTarget{1, 0xFD});
  core::AdminRequest move;
  move.op = core::AdminOp::set_id;
  move.new_id = 2;  // motor 2 is on the bus: two motors on one id would both obey it
  const auto refused = ops.run(move);
  CHECK(refused.status == core::AdminStatus::rejected);
  CHECK(refused.detail == core::AdminDetail::id_answered);
  CHECK(bench.on_sim([](rs::SimBus& b) { return b.motor(1) != nullptr; }));
  move.new_id = 9;
  CHECK(ops.run(move).status == core::AdminStatus::ok);
  CHECK(bench.on_sim([](rs::SimBus& b) { return b.motor(9) != nullptr && b.motor(1) == nullptr; }));
  CHECK(ops.read_param(rp::param_index::run_mode).status == core::AdminStatus::ok);  // addressed at 9 now
}

TEST_CASE("a direct set-id whose answer is lost finds the motor at its new id and says so") {
  Bench bench;
  SetIdAnswerLosingPort losing(*bench.port);
  DirectLink link{losing, rp::model_spec(rp::Model::rs00), std::chrono::milliseconds(50)};
  DirectOps ops(link, DirectTarget{1, 0xFD});
  const auto uid = bench.on_sim([](rs::SimBus& b) { return b.motor(1)->config().uid; });
  core::AdminRequest move;
  move.op = core::AdminOp::set_id;
  move.new_id = 9;
  const auto r = ops.run(move);
  REQUIRE(losing.answers_lost == 1);
  CHECK(r.status == core::AdminStatus::ok);
  CHECK(r.detail == core::AdminDetail::id_found_late);
  CHECK(r.uid == uid);
  CHECK_THAT(core::describe(r, "1"), Catch::Contains("now answers as id 9") && Catch::Contains("was lost"));
  CHECK(bench.on_sim([](rs::SimBus& b) { return b.motor(9) != nullptr && b.motor(1) == nullptr; }));
}

TEST_CASE(
    "calibrate --direct stops the motor first, writes iq_test, and its check tells a failed boot from a good one") {
  Bench bench;
  robstridectl::DirectRequester bus(bench.link, "sim", 0xFD, false);
  robstridectl::CalibrateOptions options;
  options.motor = "1";
  std::ostringstream out;
  std::ostringstream err;
  const auto calibrate = [&] {
    out.str("");
    err.str("");
    return robstridectl::run_direct_calibrate(bus, options, out, err);
  };
  CHECK(calibrate() == robstridectl::kExitUsage);  // the plan only
  CHECK_THAT(out.str(), Catch::Contains("--direct") && Catch::Contains("stop it first"));
  CHECK(bench.link.frames_sent() == 0);

  DirectOps ops(bench.link, DirectTarget{1, 0xFD});
  REQUIRE(ops.enable().status == core::AdminStatus::ok);
  options.confirm = true;
  REQUIRE(calibrate() == robstridectl::kExitOk);
  CHECK_THAT(out.str(), Catch::Contains("stopped it first") && Catch::Contains("power-cycle"));
  CHECK_FALSE(bench.on_sim([](rs::SimBus& b) { return b.motor(1)->enabled(); }));
  CHECK(bench.on_sim([](rs::SimBus& b) { return b.motor(1)->parameters().flash_value(rp::param_index::iq_test); }) ==
        1);

  // The boot with a load on the rotor: the check says it is still calibrating, then that it failed.
  options.confirm = false;
  options.check = true;
  bench.on_sim([](rs::SimBus& b) {
    b.motor(1)->set_load_torque(0.5);
    b.motor(1)->power_cycle(b.now_ns());
    return true;
  });
  CHECK(calibrate() == robstridectl::kExitMotorError);
  CHECK_THAT(err.str(), Catch::Contains("boot calibration is still running"));
  while (calibrate() == robstridectl::kExitMotorError && err.str().find("still running") != std::string::npos) {
  }
  CHECK_THAT(err.str(), Catch::Contains("NOT calibrated"));

  // Unloaded, the next boot calibrates, and the check says so and that iq_test is still set.
  bench.on_sim([](rs::SimBus& b) {
    b.motor(1)->set_load_torque(0);
    b.motor(1)->power_cycle(b.now_ns());
    return true;
  });
  while (calibrate() == robstridectl::kExitMotorError && err.str().find("still running") != std::string::npos) {
  }
  CHECK(err.str().empty());
  CHECK_THAT(out.str(), Catch::Contains("reads calibrated") && Catch::Contains("iq_test is still 1"));
}
