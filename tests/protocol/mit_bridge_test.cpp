// SPDX-License-Identifier: Apache-2.0
// The private-protocol vocabulary on an MIT-protocol motor: each message the daemon sends becomes
// the MIT frame that does the same, each reply the private message that says the same, and what
// the MIT protocol cannot do is refused instead of sent as something else.
#include <catch2/catch.hpp>

#include "robstride/protocol/faults.hpp"
#include "robstride/protocol/firmware.hpp"
#include "robstride/protocol/mit_bridge.hpp"
#include "robstride/protocol/parameters.hpp"

using namespace robstride::protocol;
namespace mit = robstride::protocol::mit;
namespace index = robstride::protocol::param_index;

namespace {

constexpr std::uint8_t kHost = 0xFD;
constexpr std::uint8_t kMotor = 5;

ParamWrite write(std::uint16_t param, double value) {
  const ParamInfo* info = find_parameter(param);
  REQUIRE(info != nullptr);
  return ParamWrite{kHost, kMotor, param, pack_param_value(info->type, value).value()};
}

template <typename T>
T bridged(const Message& message, mit::BridgeState& state) {
  const auto result = mit::to_mit(message, state);
  REQUIRE(result.ok());
  REQUIRE(std::holds_alternative<T>(result.value()));
  return std::get<T>(result.value());
}

mit::Status status(bool fault, MotorMode mode) {
  mit::Status s;
  s.host_id = kHost;
  s.motor_id = kMotor;
  s.position = 1.5F;
  s.velocity = -2.0F;
  s.torque = 0.25F;
  s.temperature = 31.5F;
  s.mode = mode;
  s.fault = fault;
  return s;
}

}  // namespace

TEST_CASE("mit bridge: lifecycle frames become the MIT special commands", "[protocol][mit]") {
  mit::BridgeState state;
  CHECK(bridged<mit::Enable>(Enable{kHost, kMotor}, state).motor_id == kMotor);
  CHECK(bridged<mit::Stop>(Stop{kHost, kMotor}, state).motor_id == kMotor);
  CHECK(bridged<mit::ClearFault>(ClearFault{kHost, kMotor}, state).motor_id == kMotor);
  CHECK(bridged<mit::SetZero>(SetZero{kHost, kMotor}, state).motor_id == kMotor);
  CHECK(bridged<mit::Save>(Save{kHost, kMotor}, state).motor_id == kMotor);
  // The poll of a silent motor: the MIT protocol has no harmless "who is there", and a stop is safe.
  CHECK(bridged<mit::Stop>(GetDeviceId{kHost, kMotor}, state).motor_id == kMotor);
  const auto dynamic = bridged<mit::Dynamic>(MitCommand{kMotor, 1.0F, 2.0F, 30.0F, 1.5F, -0.5F}, state);
  CHECK(dynamic == mit::Dynamic{kMotor, 1.0F, 2.0F, 30.0F, 1.5F, -0.5F});
  CHECK(bridged<mit::SetProtocol>(SetProtocol{kHost, kMotor, Protocol::private_can}, state).protocol ==
        Protocol::private_can);
  CHECK(bridged<mit::SetCanId>(SetCanId{kHost, kMotor, 9, Uid{}}, state).new_id == 9);
}

TEST_CASE("mit bridge: streamed references carry the limit last written", "[protocol][mit]") {
  mit::BridgeState state;
  const auto limit = bridged<mit::ParamWrite>(write(index::limit_spd, 3.0), state);
  CHECK(limit.index == index::limit_spd);
  const auto position = bridged<mit::PositionCommand>(write(index::loc_ref, -1.25), state);
  CHECK(position.position == -1.25F);
  CHECK(position.speed == 3.0F);

  bridged<mit::ParamWrite>(write(index::limit_cur, 4.5), state);
  const auto velocity = bridged<mit::VelocityCommand>(write(index::spd_ref, 2.0), state);
  CHECK(velocity.velocity == 2.0F);
  CHECK(velocity.current_limit == 4.5F);

  // A lower limit written later is the one the next reference carries.
  bridged<mit::ParamWrite>(write(index::limit_spd, 0.5), state);
  CHECK(bridged<mit::PositionCommand>(write(index::loc_ref, 0.0), state).speed == 0.5F);
}

TEST_CASE("mit bridge: run-mode writes become command 6, and only the modes it has", "[protocol][mit]") {
  mit::BridgeState state;
  CHECK(bridged<mit::SetRunMode>(write(index::run_mode, run_mode::operation_control), state).mode == mit::RunMode::mit);
  CHECK(bridged<mit::SetRunMode>(write(index::run_mode, run_mode::csp), state).mode == mit::RunMode::position);
  CHECK(bridged<mit::SetRunMode>(write(index::run_mode, run_mode::velocity), state).mode == mit::RunMode::velocity);
  for (const std::int32_t mode : {run_mode::current, run_mode::profile_position}) {
    const auto refused = mit::to_mit(write(index::run_mode, mode), state);
    REQUIRE_FALSE(refused.ok());
    CHECK(refused.error().code == mit::ErrorCode::no_equivalent);
  }
  const auto current = mit::to_mit(write(index::iq_ref, 1.0), state);
  REQUIRE_FALSE(current.ok());
  CHECK(mit::describe(current.error()).find("private protocol") != std::string::npos);
}

TEST_CASE("mit bridge: what the MIT protocol lacks is refused, not sent as something else", "[protocol][mit]") {
  mit::BridgeState state;
  for (const Message& m : {Message{VersionQuery{kHost, kMotor}}, Message{SetBaud{kHost, kMotor, Baud::b500k, false}},
                           Message{Feedback{}}, Message{ParamWriteEcho{}}}) {
    const auto result = mit::to_mit(m, state);
    REQUIRE_FALSE(result.ok());
    CHECK(result.error().code == mit::ErrorCode::no_equivalent);
  }
}

TEST_CASE("mit bridge: replies become the private messages that say the same", "[protocol][mit]") {
  mit::BridgeState state;
  const auto fb = mit::from_mit(status(false, MotorMode::run), state);
  REQUIRE(fb);
  const auto& feedback = std::get<Feedback>(*fb);
  CHECK(feedback.motor_id == kMotor);
  CHECK(feedback.mode == MotorMode::run);
  CHECK(feedback.faults == 0);
  CHECK(feedback.position == 1.5F);
  CHECK(feedback.temperature == 31.5F);
  CHECK_FALSE(feedback.active_report);

  const ParamBytes bytes{0x00, 0x00, 0x40, 0x40};
  const auto read = mit::from_mit(mit::ParamReply{kMotor, index::limit_spd, bytes, false}, state);
  REQUIRE(read);
  CHECK(std::get<ParamReadReply>(*read) == ParamReadReply{kMotor, 0, index::limit_spd, 0, bytes});
  // An echo proves the motor heard the write, not what it holds: never a read-back.
  const auto echo = mit::from_mit(mit::ParamReply{kMotor, index::limit_spd, bytes, true}, state);
  REQUIRE(echo);
  CHECK(std::get<ParamWriteEcho>(*echo) == ParamWriteEcho{kMotor, index::limit_spd, bytes});

  const Uid uid{1, 2, 3, 4, 5, 6, 7, 8};
  CHECK(std::get<DeviceIdReply>(*mit::from_mit(mit::UidReply{kMotor, uid}, state)).uid == uid);
  const auto word = mit::from_mit(mit::FaultStatus{kHost, kMotor, 0x81}, state);
  REQUIRE(word);
  CHECK(std::get<FaultReport>(*word).faults == 0x81);
  CHECK_FALSE(mit::from_mit(mit::Enable{kMotor}, state));
}

TEST_CASE("mit bridge: a status without flags never confirms an enable", "[protocol][mit]") {
  mit::BridgeState state;
  auto s = status(true, MotorMode::run);
  s.has_flags = false;
  const auto bridged_status = mit::from_mit(s, state);
  REQUIRE(bridged_status);
  const auto& feedback = std::get<Feedback>(*bridged_status);
  CHECK(feedback.mode == MotorMode::reset);
  CHECK(feedback.faults == 0);
}

TEST_CASE("mit bridge: a stopped motor's fault flag asks once for its fault word", "[protocol][mit]") {
  mit::BridgeState state;
  // Still running: a stop must stay a stop.
  const auto running = std::get<Feedback>(*mit::from_mit(status(true, MotorMode::run), state));
  CHECK(running.faults == feedback_fault::mit_fault_flag);
  bridged<mit::Stop>(Stop{kHost, kMotor}, state);

  mit::from_mit(status(true, MotorMode::reset), state);
  CHECK(bridged<mit::ReadFault>(Stop{kHost, kMotor}, state).motor_id == kMotor);
  mit::from_mit(status(true, MotorMode::reset), state);
  CHECK(bridged<mit::Stop>(Stop{kHost, kMotor}, state).motor_id == kMotor);

  // A clear asks again if the fault stays; a status without it forgets the read.
  bridged<mit::ClearFault>(ClearFault{kHost, kMotor}, state);
  mit::from_mit(status(true, MotorMode::reset), state);
  CHECK(std::holds_alternative<mit::ReadFault>(mit::to_mit(Stop{kHost, kMotor}, state).value()));
  mit::from_mit(status(false, MotorMode::reset), state);
  mit::from_mit(status(true, MotorMode::reset), state);
  CHECK(std::holds_alternative<mit::ReadFault>(mit::to_mit(Stop{kHost, kMotor}, state).value()));
}
