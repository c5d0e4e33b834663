// SPDX-License-Identifier: Apache-2.0
// The simulated firmware's reply matrix, through frames only.
#include <catch2/catch.hpp>

#include "sim_harness.hpp"

using namespace sim_test;
using rp::Model;

namespace {

void add_pair(Harness& h) {
  h.add(Model::rs03, 1);
  h.add(Model::rs00, 2);
}

}  // namespace

TEST_CASE("motors announce themselves with a type-0 frame at boot") {
  Harness h;
  add_pair(h);
  const auto announced = h.replies_of<rp::DeviceIdReply>(1 * kMs);
  REQUIRE(announced.size() == 2);
  CHECK(announced[0].motor_id == 1);
  CHECK(announced[1].motor_id == 2);
  CHECK(announced[0].uid == h.bus().motor(1)->config().uid);
}

TEST_CASE("a type-0 ping is answered with the uid, only by the motor addressed") {
  Harness h;
  add_pair(h);
  h.run(1 * kMs);
  h.send(rp::GetDeviceId{kHost, 1});
  const auto replies = h.replies(2 * kMs);
  REQUIRE(replies.size() == 1);
  const auto& reply = std::get<rp::DeviceIdReply>(replies[0]);
  CHECK(reply.motor_id == 1);
  h.send(rp::GetDeviceId{kHost, 9});
  CHECK(h.replies(5 * kMs).empty());
}

TEST_CASE("parameter reads answer defaults per model, unknown indices fail with status 1") {
  Harness h;
  add_pair(h);
  h.run(1 * kMs);
  CHECK(h.read(1, 0x701E, Model::rs03) == 60.0);
  CHECK(h.read(2, 0x701E) == 40.0);
  CHECK(h.read(2, 0x7026) == 1.0);
  CHECK(h.read(2, 0x700B) == Approx(14.0));
  h.send(rp::ParamRead{kHost, 2, 0x7023});
  const auto failed = h.replies_of<rp::ParamReadReply>(2 * kMs);
  REQUIRE(failed.size() == 1);
  CHECK(failed[0].status == 1);
  CHECK(failed[0].value == rp::ParamBytes{});
}

TEST_CASE("the CyberGear has no parameters past 0x7020") {
  Harness h;
  h.add(Model::cybergear, 5);
  h.run(1 * kMs);
  CHECK(h.read(5, 0x701E, Model::cybergear) == 30.0);
  h.send(rp::ParamRead{kHost, 5, 0x7024}, Model::cybergear);
  const auto r = h.replies_of<rp::ParamReadReply>(2 * kMs);
  REQUIRE(r.size() == 1);
  CHECK_FALSE(r[0].ok());
}

TEST_CASE("writes are typed, clamped to the model's range, and read-only values ignore them") {
  Harness h;
  add_pair(h);
  h.run(1 * kMs);
  h.write(2, "loc_kp", 12.5);
  CHECK(h.read(2, 0x701E) == 12.5);
  h.write(2, "limit_spd", 500.0);
  CHECK(h.read(2, 0x7017) == Approx(33.0));
  h.write(2, "canTimeout", 40000);
  CHECK(h.read(2, 0x7028) == 40000);
  h.send(rp::ParamWrite{kHost, 2, 0x701C, rp::pack_param_value(rp::ParamType::f32, 1.0).value()});
  CHECK(h.replies_of<rp::Feedback>(2 * kMs).size() == 1);
  CHECK(h.read(2, 0x701C) == Approx(48.0));
}

TEST_CASE("enable, stop and the mode bits in feedback") {
  Harness h;
  add_pair(h);
  h.run(1 * kMs);
  h.send(rp::Enable{kHost, 2});
  auto fb = h.replies_of<rp::Feedback>(2 * kMs);
  REQUIRE(fb.size() == 1);
  CHECK(fb[0].mode == rp::MotorMode::run);
  CHECK(fb[0].host_id == kHost);
  h.send(rp::Stop{kHost, 2});
  fb = h.replies_of<rp::Feedback>(2 * kMs);
  REQUIRE(fb.size() == 1);
  CHECK(fb[0].mode == rp::MotorMode::reset);
}

TEST_CASE("replies go to the host id of the request") {
  Harness h;
  add_pair(h);
  h.run(1 * kMs);
  h.send(rp::Enable{0xAA, 2});
  const auto fb = h.replies_of<rp::Feedback>(2 * kMs);
  REQUIRE(fb.size() == 1);
  CHECK(fb[0].host_id == 0xAA);
}

TEST_CASE("the version query is answered with the version reply, not telemetry") {
  Harness h;
  add_pair(h);
  h.run(1 * kMs);
  h.send(rp::VersionQuery{kHost, 1});
  const auto v = h.replies_of<rp::VersionReply>(2 * kMs);
  REQUIRE(v.size() == 1);
  CHECK(v[0].version == rp::FirmwareVersion{{0, 3, 3, 41}});
}

TEST_CASE("save keeps values across a power cycle, unsaved values are lost") {
  Harness h;
  add_pair(h);
  h.run(1 * kMs);
  h.write(2, "loc_kp", 11.0);
  h.send(rp::Save{kHost, 2});
  CHECK(h.replies_of<rp::Feedback>(2 * kMs).size() == 1);
  h.write(2, "loc_kp", 22.0);
  h.write(2, "spd_kp", 3.0);
  h.bus().motor(2)->power_cycle(h.bus().now_ns());
  const auto announced = h.replies_of<rp::DeviceIdReply>(2 * kMs);
  CHECK(announced.size() == 1);
  CHECK(h.read(2, 0x701E) == 11.0);
  CHECK(h.read(2, 0x701F) == 6.0);
}

TEST_CASE("save is answered by type 2, or by a device-id frame on firmware that does that") {
  Harness h;
  rs::MotorConfig quirky = rs::default_motor_config(Model::rs00, 3);
  quirky.quirks.save_replies_with_type0 = true;
  h.add(Model::rs00, 2);
  h.add(quirky);
  h.run(1 * kMs);
  h.send(rp::Save{kHost, 2});
  CHECK(h.replies_of<rp::Feedback>(2 * kMs).size() == 1);
  h.send(rp::Save{kHost, 3});
  const auto r = h.replies(2 * kMs);
  REQUIRE(r.size() == 1);
  CHECK(std::holds_alternative<rp::DeviceIdReply>(r[0]));
}

TEST_CASE("set id answers from the new id, the old id goes quiet") {
  Harness h;
  add_pair(h);
  h.run(1 * kMs);
  h.send(rp::SetCanId{kHost, 2, 9, {}});
  const auto r = h.replies_of<rp::DeviceIdReply>(2 * kMs);
  REQUIRE(r.size() == 1);
  CHECK(r[0].motor_id == 9);
  h.send(rp::GetDeviceId{kHost, 2});
  CHECK(h.replies(2 * kMs).empty());
  h.send(rp::GetDeviceId{kHost, 9});
  CHECK(h.replies_of<rp::DeviceIdReply>(2 * kMs).size() == 1);
}

TEST_CASE("run_mode writes are ignored while enabled, by default, accepted when stopped") {
  Harness h;
  add_pair(h);
  h.run(1 * kMs);
  h.send(rp::Enable{kHost, 2});
  h.run(2 * kMs);
  h.write(2, "run_mode", 2);
  CHECK(h.read(2, 0x7005) == 0);
  h.send(rp::Stop{kHost, 2});
  h.run(2 * kMs);
  h.write(2, "run_mode", 2);
  CHECK(h.read(2, 0x7005) == 2);
}

TEST_CASE("a motor without the run_mode quirk takes the write while enabled") {
  Harness h;
  rs::MotorConfig config = rs::default_motor_config(Model::rs00, 4);
  config.quirks.ignore_run_mode_while_enabled = false;
  h.add(config);
  h.run(1 * kMs);
  h.send(rp::Enable{kHost, 4});
  h.run(2 * kMs);
  h.write(4, "run_mode", 5);
  CHECK(h.read(4, 0x7005) == 5);
}

TEST_CASE("zero makes the current angle 0, plus add_offset, it is ignored in PP mode") {
  Harness h;
  add_pair(h);
  h.run(1 * kMs);
  h.write(2, "run_mode", 2);
  h.send(rp::Enable{kHost, 2});
  h.write(2, "spd_ref", 5.0);
  h.run(500 * kMs);
  h.send(rp::Stop{kHost, 2});
  h.run(300 * kMs);
  REQUIRE(std::fabs(h.read(2, 0x7019)) > 1.0);
  h.write(2, "run_mode", 0);
  h.send(rp::SetZero{kHost, 2});
  h.run(2 * kMs);
  CHECK(h.read(2, 0x7019) == Approx(0.0).margin(0.02));
  h.write(2, "add_offset", 1.0);
  CHECK(h.read(2, 0x7019) == Approx(1.0).margin(0.02));

  h.write(2, "add_offset", 0.0);
  h.write(2, "run_mode", 2);
  h.send(rp::Enable{kHost, 2});
  h.write(2, "spd_ref", 5.0);
  h.run(300 * kMs);
  h.send(rp::Stop{kHost, 2});
  h.run(300 * kMs);
  h.write(2, "run_mode", 1);
  const double before = h.read(2, 0x7019);
  h.send(rp::SetZero{kHost, 2});
  h.run(2 * kMs);
  CHECK(h.read(2, 0x7019) == Approx(before).margin(0.02));
}

TEST_CASE("after a power cycle the angle comes back inside the zero_sta window") {
  Harness h;
  add_pair(h);
  h.run(1 * kMs);
  h.write(2, "run_mode", 2);
  h.send(rp::Enable{kHost, 2});
  h.write(2, "spd_ref", -8.0);
  h.run(1000 * kMs);
  h.send(rp::Stop{kHost, 2});
  h.run(500 * kMs);
  REQUIRE(h.read(2, 0x7019) < -5.0);
  h.write(2, "zero_sta", 1);
  h.send(rp::Save{kHost, 2});
  h.run(2 * kMs);
  h.bus().motor(2)->power_cycle(h.bus().now_ns());
  h.run(2 * kMs);
  const double after = h.read(2, 0x7019);
  CHECK(after >= -3.1416);
  CHECK(after < 3.1416);
}

TEST_CASE("the CAN watchdog drops an enabled motor to reset when the host goes quiet") {
  Harness h;
  add_pair(h);
  h.run(1 * kMs);
  h.write(2, "canTimeout", 2000);  // 0.1 s
  h.send(rp::Enable{kHost, 2});
  h.run(50 * kMs);
  CHECK(h.bus().motor(2)->enabled());
  h.run(100 * kMs);
  CHECK(h.feedback(2).mode == rp::MotorMode::reset);
}

TEST_CASE("active reports arrive every EPScan_time period as type 24") {
  Harness h;
  add_pair(h);
  h.run(1 * kMs);
  h.send(rp::SetActiveReport{kHost, 2, true});
  auto reports = h.replies_of<rp::Feedback>(101 * kMs);
  CHECK(reports.size() == 11);  // at 0.25 ms, then every 10 ms
  for (const auto& r : reports) {
    CHECK(r.active_report);
    CHECK(r.motor_id == 2);
  }
  h.write(2, "EPScan_time", 3);  // 20 ms
  h.run(20 * kMs);
  reports = h.replies_of<rp::Feedback>(200 * kMs);
  CHECK(reports.size() == 10);
  h.send(rp::SetActiveReport{kHost, 2, false});
  h.run(2 * kMs);
  CHECK(h.replies(100 * kMs).empty());
}

TEST_CASE("old firmware reports as type 2, single-shot firmware reports once") {
  Harness h;
  rs::MotorConfig old_fw = rs::default_motor_config(Model::rs00, 3);
  old_fw.quirks.old_firmware_feedback = true;
  rs::MotorConfig single = rs::default_motor_config(Model::rs00, 4);
  single.quirks.active_report_single_shot = true;
  h.add(old_fw);
  h.add(single);
  h.run(1 * kMs);
  h.send(rp::SetActiveReport{kHost, 3, true});
  h.send(rp::SetActiveReport{kHost, 4, true});
  const auto reports = h.replies_of<rp::Feedback>(100 * kMs);
  int from3 = 0;
  int from4 = 0;
  for (const auto& r : reports) {
    if (r.motor_id == 3) {
      ++from3;
      CHECK_FALSE(r.active_report);
    } else {
      ++from4;
      CHECK(r.active_report);
    }
  }
  CHECK(from3 >= 9);
  CHECK(from4 == 1);
}

TEST_CASE("feedback angle wraps inside ±4π while mechPos keeps counting") {
  Harness h;
  add_pair(h);
  h.run(1 * kMs);
  h.write(2, "run_mode", 2);
  h.send(rp::Enable{kHost, 2});
  h.write(2, "spd_ref", 20.0);
  h.run(1200 * kMs);
  const double mech = h.read(2, 0x7019);
  const auto fb = h.feedback(2);
  REQUIRE(mech > 4 * 3.1416);
  CHECK(fb.position == Approx(mech - 8 * 3.14159265).margin(0.3));
}

TEST_CASE("frames the firmware does not understand get no answer") {
  Harness h;
  add_pair(h);
  h.run(1 * kMs);
  rp::CanFrame bad;
  bad.id = 0x0500FD02;  // type 5: encoder calibration, undocumented
  h.send_frame(bad);
  rp::CanFrame short_frame;
  short_frame.id = 0x0300FD02;
  short_frame.dlc = 2;
  h.send_frame(short_frame);
  CHECK(h.replies(5 * kMs).empty());
  CHECK_FALSE(h.bus().motor(2)->enabled());
}

TEST_CASE("a protocol switch takes effect after a power cycle, and the motor then ignores private frames") {
  Harness h;
  add_pair(h);
  h.run(1 * kMs);
  h.send(rp::SetProtocol{kHost, 2, rp::Protocol::mit});
  CHECK(h.replies_of<rp::DeviceIdReply>(2 * kMs).size() == 1);
  h.send(rp::GetDeviceId{kHost, 2});
  CHECK(h.replies(2 * kMs).size() == 1);
  h.bus().motor(2)->power_cycle(h.bus().now_ns());
  h.run(2 * kMs);
  h.send(rp::GetDeviceId{kHost, 2});
  CHECK(h.replies(5 * kMs).empty());
}
