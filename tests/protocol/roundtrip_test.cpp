// SPDX-License-Identifier: Apache-2.0
// Every encoder, decoded back, over each model's full range.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "robstride/protocol/codec.hpp"
#include "robstride/protocol/scaling.hpp"

using namespace robstride::protocol;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

Message roundtrip(const Message& m, const ModelSpec& spec, Direction direction) {
  const auto frame = encode(m, spec.ranges);
  REQUIRE(frame.ok());
  const auto back =
      direction == Direction::to_motor ? decode_request(frame.value(), spec) : decode_reply(frame.value(), spec);
  REQUIRE(back.ok());
  return back.value();
}

// Encoding floors to the field's grid: the decoded value is at most one step
// below the clamped input and above it only by the 2 % grid tolerance.
void check_scaled(float decoded, float input, float min, float max) {
  const float expected = std::clamp(input, min, max);
  const float step = scale_step(min, max, kPrivateFieldBits);
  CHECK(decoded <= expected + step * 0.021F);
  CHECK(expected - decoded <= step * 1.001F);
}

float sample(std::mt19937& rng, float max, bool from_zero) {
  // Reach 20 % past the limits so clamping is exercised too.
  std::uniform_real_distribution<float> dist(from_zero ? -0.2F * max : -1.2F * max, 1.2F * max);
  return dist(rng);
}

}  // namespace

TEST_CASE("type-1 commands round-trip over every model's range, clamped at the limits") {
  std::mt19937 rng(20261212);
  for (const Model model : kAllModels) {
    const ModelSpec spec = model_spec(model);
    const Ranges& r = spec.ranges;
    for (int i = 0; i < 2000; ++i) {
      const MitCommand in{42,
                          sample(rng, r.position_max, false),
                          sample(rng, r.velocity_max, false),
                          sample(rng, r.kp_max, true),
                          sample(rng, r.kd_max, true),
                          sample(rng, r.torque_max, false)};
      const auto out = std::get<MitCommand>(roundtrip(in, spec, Direction::to_motor));
      CHECK(out.motor_id == 42);
      check_scaled(out.position, in.position, -r.position_max, r.position_max);
      check_scaled(out.velocity, in.velocity, -r.velocity_max, r.velocity_max);
      check_scaled(out.kp, in.kp, 0, r.kp_max);
      check_scaled(out.kd, in.kd, 0, r.kd_max);
      check_scaled(out.torque, in.torque, -r.torque_max, r.torque_max);
    }
  }
}

TEST_CASE("type-1 limits decode to the model's limits") {
  for (const Model model : kAllModels) {
    const ModelSpec spec = model_spec(model);
    const Ranges& r = spec.ranges;
    const auto hi =
        std::get<MitCommand>(roundtrip(MitCommand{1, 1e6F, 1e6F, 1e6F, 1e6F, 1e6F}, spec, Direction::to_motor));
    CHECK(hi.position == Approx(r.position_max));
    CHECK(hi.velocity == Approx(r.velocity_max));
    CHECK(hi.kp == Approx(r.kp_max));
    CHECK(hi.kd == Approx(r.kd_max));
    CHECK(hi.torque == Approx(r.torque_max));
    const auto lo =
        std::get<MitCommand>(roundtrip(MitCommand{1, -1e6F, -1e6F, -1e6F, -1e6F, -1e6F}, spec, Direction::to_motor));
    CHECK(lo.position == Approx(-r.position_max));
    CHECK(lo.velocity == Approx(-r.velocity_max));
    CHECK(lo.kp == 0.0F);
    CHECK(lo.kd == 0.0F);
    CHECK(lo.torque == Approx(-r.torque_max));
  }
}

TEST_CASE("NaN or infinity in any type-1 field is refused, not clamped") {
  const Ranges r = manual_ranges(Model::rs03);
  for (const float bad : {kNaN, kInf, -kInf}) {
    for (int field = 0; field < 5; ++field) {
      MitCommand m{1, 0.5F, 0.5F, 1.0F, 0.1F, 0.5F};
      float* fields[] = {&m.position, &m.velocity, &m.kp, &m.kd, &m.torque};
      *fields[field] = bad;
      const auto result = encode(m, r);
      REQUIRE_FALSE(result.ok());
      CHECK(result.error().code == CodecErrorCode::non_finite_input);
    }
  }
}

TEST_CASE("feedback and active reports round-trip with mode, faults and temperature") {
  std::mt19937 rng(7);
  for (const Model model : kAllModels) {
    const ModelSpec spec = model_spec(model);
    const Ranges& r = spec.ranges;
    for (int i = 0; i < 1000; ++i) {
      Feedback in;
      in.motor_id = static_cast<std::uint8_t>(1 + i % 127);
      in.host_id = 0xFD;
      in.mode = static_cast<MotorMode>(i % 3);
      in.faults = static_cast<std::uint8_t>(i % 64);
      in.position = sample(rng, r.position_max, false);
      in.velocity = sample(rng, r.velocity_max, false);
      in.torque = sample(rng, r.torque_max, false);
      in.temperature = static_cast<float>(i % 1500) / 10.0F;
      in.active_report = (i % 2) == 0;
      const auto out = std::get<Feedback>(roundtrip(in, spec, Direction::to_host));
      CHECK(out.motor_id == in.motor_id);
      CHECK(out.host_id == in.host_id);
      CHECK(out.mode == in.mode);
      CHECK(out.faults == in.faults);
      CHECK(out.active_report == in.active_report);
      CHECK(out.temperature == Approx(in.temperature).margin(0.05));
      check_scaled(out.position, in.position, -r.position_max, r.position_max);
      check_scaled(out.velocity, in.velocity, -r.velocity_max, r.velocity_max);
      check_scaled(out.torque, in.torque, -r.torque_max, r.torque_max);
    }
  }
}

TEST_CASE("NaN or infinity in feedback is refused") {
  Feedback fb;
  fb.temperature = kNaN;
  CHECK(encode(fb, manual_ranges(Model::rs00)).error().code == CodecErrorCode::non_finite_input);
  fb.temperature = 20;
  fb.position = kInf;
  CHECK(encode(fb, manual_ranges(Model::rs00)).error().code == CodecErrorCode::non_finite_input);
}

TEST_CASE("messages without scaled fields round-trip exactly") {
  const ModelSpec rs = model_spec(Model::rs02);
  const ModelSpec cg = model_spec(Model::cybergear);
  const std::vector<Message> requests{
      GetDeviceId{0xFD, 5},
      Enable{0xFF, 6},
      Stop{0x00, 7},
      ClearFault{0xAA, 8},
      VersionQuery{0xFD, 9},
      SetZero{0xFD, 10},
      SetCanId{0xFD, 11, 12, {1, 2, 3, 4, 5, 6, 7, 8}},
      ParamRead{0xFD, 13, 0x7019},
      ParamWrite{0xFD, 14, 0x7028, pack_param_value(ParamType::u32, 20000).value()},
      Save{0xFD, 15},
      SetBaud{0xFD, 16, Baud::b125k, false},
      SetActiveReport{0xFD, 17, false},
      SetActiveReport{0xFD, 17, true},
      SetProtocol{0xFD, 18, Protocol::canopen},
  };
  for (const Message& m : requests) {
    CHECK(roundtrip(m, rs, Direction::to_motor) == m);
  }
  const Message cybergear_baud = SetBaud{0xFD, 19, Baud::b500k, true};
  CHECK(roundtrip(cybergear_baud, cg, Direction::to_motor) == cybergear_baud);

  const std::vector<Message> replies{
      DeviceIdReply{20, {9, 8, 7, 6, 5, 4, 3, 2}},
      VersionReply{21, 0xFD, FirmwareVersion{{0, 2, 3, 32}}, 0x07},
      ParamReadReply{22, 0xFD, 0x701E, 0, pack_param_value(ParamType::f32, 60.0).value()},
      ParamReadReply{22, 0xFD, 0x7023, 1, {}},
      FaultReport{23, 0xFD, 0x00014081, 0x1},
  };
  for (const Message& m : replies) {
    CHECK(roundtrip(m, rs, Direction::to_host) == m);
  }
}

TEST_CASE("encoder refuses codes outside their enumerations") {
  const Ranges r = manual_ranges(Model::rs00);
  CHECK(encode(SetBaud{0xFD, 1, static_cast<Baud>(9), false}, r).error().code == CodecErrorCode::bad_argument);
  CHECK(encode(SetProtocol{0xFD, 1, static_cast<Protocol>(3)}, r).error().code == CodecErrorCode::bad_argument);
  Feedback fb;
  fb.mode = static_cast<MotorMode>(3);
  CHECK(encode(fb, r).error().code == CodecErrorCode::bad_argument);
}
