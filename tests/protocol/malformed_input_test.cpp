// SPDX-License-Identifier: Apache-2.0
// Frames that are not what they seem yield error values.
#include <catch2/catch.hpp>

#include "robstride/protocol/codec.hpp"

using namespace robstride::protocol;

namespace {

const ModelSpec kSpec = model_spec(Model::rs00);

CanFrame frame(std::uint32_t id, std::array<std::uint8_t, 8> data = {}) {
  CanFrame f;
  f.id = id;
  f.data = data;
  return f;
}

CodecErrorCode reply_error(const CanFrame& f) {
  const auto r = decode_reply(f, kSpec);
  REQUIRE_FALSE(r.ok());
  return r.error().code;
}

CodecErrorCode request_error(const CanFrame& f) {
  const auto r = decode_request(f, kSpec);
  REQUIRE_FALSE(r.ok());
  return r.error().code;
}

}  // namespace

TEST_CASE("a standard id, a remote frame, or a DLC other than 8 is refused in both directions") {
  CanFrame standard = frame(0x123);
  standard.extended = false;
  CHECK(reply_error(standard) == CodecErrorCode::standard_id);
  CHECK(request_error(standard) == CodecErrorCode::standard_id);

  CanFrame remote = frame(0x02000AFD);
  remote.remote = true;
  CHECK(reply_error(remote) == CodecErrorCode::remote_frame);

  for (const int dlc_value : {0, 1, 7}) {
    const auto dlc = static_cast<std::uint8_t>(dlc_value);
    CanFrame short_frame = frame(0x0600FD01, {1});
    short_frame.dlc = dlc;
    CHECK(request_error(short_frame) == CodecErrorCode::wrong_dlc);
    CHECK(decode_request(short_frame, kSpec).error().detail == dlc);
  }
  CanFrame long_dlc = frame(0x02000AFD);
  long_dlc.dlc = 15;
  CHECK(reply_error(long_dlc) == CodecErrorCode::wrong_dlc);

  CHECK(reply_error(frame(0x3FFFFFFF)) == CodecErrorCode::id_out_of_range);
}

TEST_CASE("undocumented communication types are unknown") {
  for (const std::uint32_t type : {5U, 8U, 11U, 19U, 20U, 26U, 31U}) {
    const CanFrame f = frame(type << 24 | 0xFD01);
    CHECK(request_error(f) == CodecErrorCode::unknown_type);
    CHECK(reply_error(f) == CodecErrorCode::unknown_type);
  }
}

TEST_CASE("frames decoded in the wrong direction are refused") {
  CHECK(request_error(frame(0x02000AFD)) == CodecErrorCode::not_a_request);
  CHECK(request_error(frame(0x15000AFD)) == CodecErrorCode::not_a_request);
  CHECK(request_error(frame(0x00007FFE)) == CodecErrorCode::not_a_request);
  CHECK(reply_error(frame(0x0300FD01)) == CodecErrorCode::not_a_reply);
  CHECK(reply_error(frame(0x0000FD01)) == CodecErrorCode::not_a_reply);
}

TEST_CASE("a version reply is never decoded as telemetry") {
  const auto r = decode_reply(frame(0x020015FD, {0x00, 0xC4, 0x56, 0x00, 0x03, 0x01, 0x29, 0x07}), kSpec);
  REQUIRE(r.ok());
  CHECK(std::holds_alternative<VersionReply>(r.value()));
}

TEST_CASE("an undefined mode state is an error, not a guess") {
  CHECK(reply_error(frame(0x02C00AFD)) == CodecErrorCode::bad_mode_state);
}

TEST_CASE("payloads that do not match their type's layout are refused") {
  CHECK(request_error(frame(0x0400FD01, {2})) == CodecErrorCode::bad_payload);
  CHECK(request_error(frame(0x0600FD01, {0})) == CodecErrorCode::bad_payload);
  CHECK(request_error(frame(0x1600FD01)) == CodecErrorCode::bad_payload);
  CHECK(request_error(frame(0x1600FD01, {2})) == CodecErrorCode::bad_payload);
  CHECK(request_error(frame(0x1800FD01, {1, 2, 3, 4, 5, 0, 1, 0})) == CodecErrorCode::bad_payload);
  CHECK(request_error(frame(0x1800FD01, {1, 2, 3, 4, 5, 6, 2, 0})) == CodecErrorCode::bad_payload);
  CHECK(request_error(frame(0x1700FD01, {1, 2, 3, 4, 5, 6, 0, 0})) == CodecErrorCode::bad_payload);
  CHECK(request_error(frame(0x1900FD01, {1, 2, 3, 4, 5, 6, 3, 0})) == CodecErrorCode::bad_payload);
}

TEST_CASE("every error has a sentence that names the offending value") {
  CHECK(describe(CodecError{CodecErrorCode::wrong_dlc, 3}).find("DLC 3") != std::string::npos);
  CHECK(describe(CodecError{CodecErrorCode::unknown_type, 19}).find("19") != std::string::npos);
  CHECK(describe(CodecError{CodecErrorCode::standard_id, 0x123}).find("0x123") != std::string::npos);
}

TEST_CASE("direction of an observed frame") {
  const auto& hosts = kCommonHostIds;
  CHECK(guess_direction(frame(0x11007FFD, {0x1E, 0x70, 0, 0, 0, 0, 0xF0, 0x41}), hosts) == Direction::to_host);
  CHECK(guess_direction(frame(0x1100FD7F, {0x1E, 0x70}), hosts) == Direction::to_motor);
  CHECK(guess_direction(frame(0x110115FD, {0x03, 0x10}), hosts) == Direction::to_host);
  CHECK(guess_direction(frame(0x00007FFE), hosts) == Direction::to_host);
  CHECK(guess_direction(frame(0x0000FD7F), hosts) == Direction::to_motor);
  CHECK(guess_direction(frame(0x18000AFD, {0x80, 0, 0x80, 0, 0x80, 0, 0x01, 0x40}), hosts) == Direction::to_host);
  CHECK(guess_direction(frame(0x1800FD0A, {1, 2, 3, 4, 5, 6, 1, 8}), hosts) == Direction::to_motor);
  CHECK(guess_direction(frame(0x02000AFD), hosts) == Direction::to_host);
  CHECK(guess_direction(frame(0x0300FD0A), hosts) == Direction::to_motor);
  // Host 0x05 is not a common one: with no host match the payload decides.
  const std::array<std::uint8_t, 1> odd_host{0x05};
  CHECK(guess_direction(frame(0x11000A05, {0x1E, 0x70, 0, 0, 0, 0, 0xF0, 0x41}), odd_host) == Direction::to_host);
  CHECK(motor_id_of(frame(0x11007FFD), Direction::to_host) == 0x7F);
  CHECK(motor_id_of(frame(0x1100FD7F), Direction::to_motor) == 0x7F);
}
