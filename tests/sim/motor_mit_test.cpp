// SPDX-License-Identifier: Apache-2.0
// The simulated firmware in the MIT protocol (reference §A12): its replies, its three modes, and
// the protocol switch, which takes effect at a power cycle, either way.
#include <catch2/catch.hpp>

#include "robstride/protocol/mit.hpp"
#include "sim_harness.hpp"

using namespace sim_test;
using rp::Model;
namespace mit = robstride::protocol::mit;

namespace {

constexpr std::uint8_t kId = 5;

rs::MotorConfig mit_motor(Model model = Model::rs02) {
  rs::MotorConfig c = rs::default_motor_config(model, kId);
  c.protocol = rp::Protocol::mit;
  return c;
}

void send_mit(Harness& h, const mit::Message& m, Model model = Model::rs02) {
  const auto frame = mit::encode(m, rp::manual_ranges(model));
  REQUIRE(frame.ok());
  h.send_frame(frame.value());
}

std::vector<mit::Message> mit_replies(Harness& h, std::int64_t ns, Model model = Model::rs02) {
  std::vector<mit::Message> out;
  for (const auto& f : h.run(ns)) {
    const auto decoded = mit::decode_reply(f.frame, rp::manual_ranges(model), rp::kCommonHostIds);
    REQUIRE(decoded.ok());
    out.push_back(decoded.value());
  }
  return out;
}

template <typename T>
std::vector<T> mit_replies_of(Harness& h, std::int64_t ns) {
  std::vector<T> out;
  for (const auto& m : mit_replies(h, ns)) {
    if (std::holds_alternative<T>(m)) {
      out.push_back(std::get<T>(m));
    }
  }
  return out;
}

mit::Status status_after(Harness& h, const mit::Message& m) {
  send_mit(h, m);
  const auto replies = mit_replies_of<mit::Status>(h, 2 * kMs);
  REQUIRE(replies.size() == 1);
  return replies.front();
}

}  // namespace

TEST_CASE("an MIT-protocol motor answers enable and stop with a status from the host id, and ignores 29-bit frames") {
  Harness h;
  h.add(mit_motor());
  CHECK(h.run(2 * kMs).empty());  // no type-0 announcement: that is the private protocol's
  h.send(rp::Enable{kHost, kId}, Model::rs02);
  CHECK(h.run(2 * kMs).empty());
  const auto enabled = status_after(h, mit::Enable{kId});
  CHECK(enabled.host_id == kHost);
  CHECK(enabled.motor_id == kId);
  CHECK(enabled.mode == rp::MotorMode::run);
  CHECK(h.bus().motor(kId)->enabled());
  const auto stopped = status_after(h, mit::Stop{kId});
  CHECK(stopped.mode == rp::MotorMode::reset);
  CHECK_FALSE(h.bus().motor(kId)->enabled());
}

TEST_CASE("MIT protocol: command 3 drives the PD loop to its target") {
  Harness h;
  h.add(mit_motor());
  status_after(h, mit::Enable{kId});
  mit::Status last;
  for (int i = 0; i < 500; ++i) {
    send_mit(h, mit::Dynamic{kId, 1.0F, 0.0F, 30.0F, 1.0F, 0.0F});
    const auto replies = mit_replies_of<mit::Status>(h, 2 * kMs);
    REQUIRE(replies.size() == 1);
    last = replies.front();
  }
  CHECK(last.position == Approx(1.0F).margin(0.02));
  CHECK(h.bus().motor(kId)->position() == Approx(1.0).margin(0.02));
}

TEST_CASE("MIT protocol: command 6 chooses velocity or position mode, commands 11 and 10 drive them") {
  Harness h;
  h.add(mit_motor());
  status_after(h, mit::SetRunMode{kId, mit::RunMode::velocity});
  status_after(h, mit::Enable{kId});
  for (int i = 0; i < 300; ++i) {
    send_mit(h, mit::VelocityCommand{kId, 3.0F, 10.0F});
    h.run(2 * kMs);
  }
  CHECK(h.bus().motor(kId)->physics().velocity == Approx(3.0).margin(0.2));
  status_after(h, mit::SetRunMode{kId, mit::RunMode::position});  // ignored while enabled, as run_mode writes are
  CHECK(h.bus().motor(kId)->parameters().get(rp::param_index::run_mode) == rp::run_mode::velocity);
  status_after(h, mit::Stop{kId});
  status_after(h, mit::SetRunMode{kId, mit::RunMode::position});
  status_after(h, mit::Enable{kId});
  for (int i = 0; i < 500; ++i) {
    send_mit(h, mit::PositionCommand{kId, -0.5F, 5.0F});
    h.run(2 * kMs);
  }
  CHECK(h.bus().motor(kId)->position() == Approx(-0.5).margin(0.02));
}

TEST_CASE("MIT protocol: parameters are read and written on 0x300/0x400, and saved with command 12") {
  Harness h;
  h.add(mit_motor());
  h.run(kMs);
  send_mit(h, mit::ParamRead{kId, rp::param_index::loc_kp});
  const auto read = mit_replies_of<mit::ParamReply>(h, 2 * kMs);
  REQUIRE(read.size() == 1);
  CHECK_FALSE(read[0].write_echo);
  CHECK(rp::unpack_param_value(rp::ParamType::f32, read[0].value) ==
        h.bus().motor(kId)->parameters().get(rp::param_index::loc_kp));
  const auto value = rp::pack_param_value(rp::ParamType::f32, 12.5).value();
  send_mit(h, mit::ParamWrite{kId, rp::param_index::loc_kp, value});
  const auto echo = mit_replies_of<mit::ParamReply>(h, 2 * kMs);
  REQUIRE(echo.size() == 1);
  CHECK(echo[0].write_echo);
  CHECK(echo[0].value == value);
  CHECK(h.bus().motor(kId)->parameters().get(rp::param_index::loc_kp) == 12.5);
  send_mit(h, mit::Save{kId});
  const auto saved = mit_replies_of<mit::UidReply>(h, 2 * kMs);
  REQUIRE(saved.size() == 1);
  CHECK(saved[0].uid == h.bus().motor(kId)->config().uid);
  h.bus().motor(kId)->power_cycle(h.bus().now_ns());
  CHECK(h.bus().motor(kId)->parameters().get(rp::param_index::loc_kp) == 12.5);
  send_mit(h, mit::ParamRead{0x7F, rp::param_index::loc_kp});  // another id: silence
  CHECK(h.run(2 * kMs).empty());
}

TEST_CASE("MIT protocol: the motor's own watchdog (canTimeout, written on 0x400) stops a silent host") {
  Harness h;
  h.add(mit_motor());
  send_mit(h, mit::ParamWrite{kId, rp::param_index::can_timeout,
                              rp::pack_param_value(rp::ParamType::u32, 4000).value()});  // 200 ms
  h.run(2 * kMs);
  status_after(h, mit::Enable{kId});
  h.run(150 * kMs);
  CHECK(h.bus().motor(kId)->enabled());
  h.run(100 * kMs);
  CHECK_FALSE(h.bus().motor(kId)->enabled());
}

TEST_CASE("MIT protocol: a fault shows in the status flag and the fault reply, and clears with command 5") {
  Harness h;
  h.add(mit_motor());
  status_after(h, mit::Enable{kId});
  h.bus().motor(kId)->inject_fault(rs::InjectedFault::uncalibrated, h.bus().now_ns());
  const auto unsolicited = mit_replies_of<mit::Status>(h, 2 * kMs);
  REQUIRE(unsolicited.size() == 1);
  CHECK(unsolicited[0].fault);
  CHECK(unsolicited[0].mode == rp::MotorMode::reset);
  send_mit(h, mit::ReadFault{kId, 0});
  const auto fault = mit_replies_of<mit::FaultStatus>(h, 2 * kMs);
  REQUIRE(fault.size() == 1);
  CHECK(fault[0].faults == (1U << 7));
  CHECK_FALSE(status_after(h, mit::ClearFault{kId}).fault);
}

TEST_CASE("MIT protocol: command 9 moves the status replies to another host id") {
  Harness h;
  h.add(mit_motor());
  send_mit(h, mit::SetHostId{kId, 0xAA});
  CHECK(mit_replies_of<mit::UidReply>(h, 2 * kMs).size() == 1);
  CHECK(status_after(h, mit::Enable{kId}).host_id == 0xAA);
}

TEST_CASE("MIT protocol: the 16-bit temperature layout, for firmware that reads it so") {
  Harness h;
  rs::MotorConfig c = mit_motor();
  c.mit_status_layout = mit::StatusLayout::temperature16;
  h.add(c);
  h.bus().motor(kId)->set_temperature(41.5);
  send_mit(h, mit::Enable{kId});
  const auto frames = h.run(2 * kMs);
  REQUIRE(frames.size() == 1);
  const auto plain = mit::decode_reply(frames[0].frame, rp::manual_ranges(Model::rs02), rp::kCommonHostIds,
                                       mit::StatusLayout::temperature16);
  REQUIRE(plain.ok());
  CHECK(std::get<mit::Status>(plain.value()).temperature == Approx(41.5F).margin(0.15));
  CHECK_FALSE(std::get<mit::Status>(plain.value()).has_flags);
}

TEST_CASE("the protocol switch takes effect at the power cycle, both ways") {
  Harness h;
  h.add(Model::rs02, kId);
  h.run(2 * kMs);
  h.send(rp::SetProtocol{kHost, kId, rp::Protocol::mit}, Model::rs02);
  CHECK(h.replies_of<rp::DeviceIdReply>(2 * kMs).size() == 1);
  CHECK(h.bus().motor(kId)->protocol_in_use() == rp::Protocol::private_can);  // until the power cycle
  h.bus().motor(kId)->power_cycle(h.bus().now_ns());
  CHECK(h.bus().motor(kId)->protocol_in_use() == rp::Protocol::mit);
  h.send(rp::GetDeviceId{kHost, kId}, Model::rs02);
  CHECK(h.run(2 * kMs).empty());
  CHECK(status_after(h, mit::Stop{kId}).motor_id == kId);
  // Back with command 8.
  send_mit(h, mit::SetProtocol{kId, rp::Protocol::private_can});
  CHECK(mit_replies_of<mit::UidReply>(h, 2 * kMs).size() == 1);
  h.bus().motor(kId)->power_cycle(h.bus().now_ns());
  CHECK(h.bus().motor(kId)->protocol_in_use() == rp::Protocol::private_can);
  CHECK(h.replies_of<rp::DeviceIdReply>(2 * kMs).size() == 1);  // it announces itself again at boot
  h.send(rp::GetDeviceId{kHost, kId}, Model::rs02);
  CHECK(h.replies_of<rp::DeviceIdReply>(2 * kMs).size() == 1);
}

TEST_CASE("MIT protocol: a stray ...00 FD is a switch back to the private protocol, not a stop") {
  Harness h;
  h.add(mit_motor());
  status_after(h, mit::Enable{kId});
  std::array<std::uint8_t, 8> stray{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x00, 0xFD};
  rp::CanFrame frame;
  frame.id = kId;
  frame.extended = false;
  frame.data = stray;
  h.send_frame(frame);
  CHECK(mit_replies_of<mit::UidReply>(h, 2 * kMs).size() == 1);
  CHECK(h.bus().motor(kId)->enabled());  // not stopped
  h.bus().motor(kId)->power_cycle(h.bus().now_ns());
  CHECK(h.bus().motor(kId)->protocol_in_use() == rp::Protocol::private_can);
}
