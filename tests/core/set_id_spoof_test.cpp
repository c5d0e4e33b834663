// SPDX-License-Identifier: Apache-2.0
// Set-id against a node that forges the answer: it sniffed the motor's uid and answers the
// set-id from the new id itself, while the real motor ignored the frame.
#include <catch2/catch.hpp>

#include <limits>

#include <optional>
#include <string>

#include "sim_rig.hpp"

using namespace robstride;
using core::AdminDetail;
using core::AdminStatus;
using core::Lifecycle;
using rig::kMs;

namespace {

// Runs the rig in 50 µs steps until `tag`'s final result; each set-id the sniffer sees is answered
// from its new id with `forged_uid`, and a forged state of +10.999 rad follows, as the attacker's would.
std::optional<core::AdminResult> set_id_with_forger(rig::Rig& rig, std::uint8_t new_id,
                                                    const protocol::Uid& forged_uid) {
  core::AdminRequest r = rig::Rig::set_id_request(0, new_id);
  r.tag = ++rig.last_tag;
  REQUIRE(rig.inbox->submit(r));
  const auto& ranges = protocol::model_spec(protocol::Model::rs00).ranges;
  for (int i = 0; i < 100'000; ++i) {
    rig.run(50'000);
    for (const auto& m : rig.sniffed_requests()) {
      if (std::holds_alternative<protocol::SetCanId>(m)) {
        const auto reply = protocol::encode(protocol::DeviceIdReply{new_id, forged_uid}, ranges);
        REQUIRE(rig.sniffer->send(reply.value()) == can::SendStatus::sent);
        protocol::Feedback fb;
        fb.motor_id = new_id;
        fb.host_id = rig.settings.host_id;
        fb.position = 10.999F;
        REQUIRE(rig.sniffer->send(protocol::encode(fb, ranges).value()) == can::SendStatus::sent);
      }
    }
    for (const auto& result : rig.results) {
      if (result.tag == r.tag && result.status != AdminStatus::progress) {
        return result;
      }
    }
  }
  return std::nullopt;
}

}  // namespace

TEST_CASE("set-id answered by a forger with the sniffed uid: the motor still answers at its old id, nothing moves") {
  rig::Rig rig({rig::motor("hip", 1, protocol::Model::rs00)},
               [](sim::MotorConfig& c) { c.quirks.ignore_set_id = true; });
  REQUIRE(rig.ready());
  const protocol::Uid uid = rig.bus.motor(1)->config().uid;
  const auto result = set_id_with_forger(rig, 9, uid);
  REQUIRE(result);
  CHECK(result->status == AdminStatus::motor_error);
  CHECK(result->detail == AdminDetail::id_not_moved);
  CHECK_THAT(core::describe(*result, "hip"), Catch::Contains("nothing changed, the motor keeps its id"));
  rig.run(100 * kMs);
  CHECK(rig.status(0).can_id == 1);
  CHECK(rig.loop->current_id(0) == 1);
  CHECK(rig.status(0).lifecycle == Lifecycle::disabled);
  CHECK(rig.status(0).position < 1.0F);  // the real motor's, not the forger's 10.999
}

TEST_CASE("set-id answered from the new id with another uid is refused, and the motor keeps its id") {
  rig::Rig rig({rig::motor("hip", 1, protocol::Model::rs00)},
               [](sim::MotorConfig& c) { c.quirks.ignore_set_id = true; });
  REQUIRE(rig.ready());
  protocol::Uid other = rig.bus.motor(1)->config().uid;
  other[0] ^= 0xFF;
  const auto result = set_id_with_forger(rig, 9, other);
  REQUIRE(result);
  CHECK(result->detail == AdminDetail::uid_mismatch);
  CHECK(rig.status(0).can_id == 1);
}

TEST_CASE("set-id of a motor at 20 Hz: probing other ids is no missed reply, and it follows the motor") {
  rig::Rig rig({rig::motor("hip", 1, protocol::Model::rs00, 20)});
  REQUIRE(rig.ready());
  const auto moved = rig.request(rig::Rig::set_id_request(0, 9));
  REQUIRE(moved);
  CHECK(moved->status == AdminStatus::ok);
  CHECK(moved->uid == rig.bus.motor(9)->config().uid);
  CHECK(rig.status(0).can_id == 9);
  CHECK(rig.status(0).lifecycle != Lifecycle::offline);
  CHECK(rig.status(0).missed_in_a_row == 0);
}

TEST_CASE("set-id the motor ignores, with no answer from the new id: it still answers at its old id, nothing moves") {
  rig::Rig rig({rig::motor("hip", 1, protocol::Model::rs00)},
               [](sim::MotorConfig& c) { c.quirks.ignore_set_id = true; });
  REQUIRE(rig.ready());
  const auto result = rig.request(rig::Rig::set_id_request(0, 9));
  REQUIRE(result);
  CHECK(result->status == AdminStatus::motor_error);
  CHECK(result->detail == AdminDetail::id_ignored);
  CHECK_THAT(core::describe(*result, "hip"), Catch::Contains("still answers at its old id"));
  CHECK(rig.status(0).can_id == 1);
  CHECK(rig.loop->current_id(0) == 1);
}

TEST_CASE("set-id after which neither id answers: a timeout that says where to look, and the motor is not followed") {
  rig::Rig rig({rig::motor("hip", 1, protocol::Model::rs00)},
               [](sim::MotorConfig& c) { c.quirks.ignore_set_id = true; });
  REQUIRE(rig.ready());
  core::AdminRequest r = rig::Rig::set_id_request(0, 9);
  r.tag = ++rig.last_tag;
  REQUIRE(rig.inbox->submit(r));
  std::optional<core::AdminResult> result;
  for (int i = 0; i < 100'000 && !result; ++i) {
    rig.run(50'000);
    for (const auto& m : rig.sniffed_requests()) {
      if (std::holds_alternative<protocol::SetCanId>(m)) {
        rig.bus.motor(1)->set_silent(true);  // from the set-id on it answers nothing, at either id
      }
    }
    for (const auto& got : rig.results) {
      if (got.tag == r.tag && got.status != AdminStatus::progress) {
        result = got;
      }
    }
  }
  REQUIRE(result);
  CHECK(result->status == AdminStatus::timeout);
  CHECK(result->detail == AdminDetail::id_lost);
  CHECK_THAT(core::describe(*result, "hip"),
             Catch::Contains("robstridectl scan BUS --start-id 9 --end-id 9") && Catch::Contains("asked again"));
  CHECK(rig.status(0).can_id == 1);
}

TEST_CASE("set-id whose answer is lost on a busy bus: the daemon finds the motor at its new id and follows it") {
  rig::Rig rig({rig::motor("hip", 1, protocol::Model::rs00)});
  REQUIRE(rig.ready());
  const auto uid = rig.bus.motor(1)->config().uid;
  core::AdminRequest r = rig::Rig::set_id_request(0, 9);
  r.tag = ++rig.last_tag;
  REQUIRE(rig.inbox->submit(r));
  std::optional<core::AdminResult> result;
  std::int64_t lossy_until = 0;
  bool offline_seen = false;
  for (int i = 0; i < 100'000 && !result; ++i) {
    rig.run(50'000);
    for (const auto& m : rig.sniffed_requests()) {
      // From the probe of the new id on (just before the set-id) every frame the motor sends is lost
      // for 80 ms: it moves, but its answer never comes.
      const auto* probe = std::get_if<protocol::GetDeviceId>(&m);
      if (probe != nullptr && probe->motor_id == 9 && lossy_until == 0) {
        sim::WireFaults lost;
        lost.drop = 1.0;
        REQUIRE(rig.bus.set_motor_wire_faults(1, lost));
        lossy_until = rig.now + 80 * kMs;
      }
    }
    if (lossy_until != 0 && rig.now >= lossy_until) {
      REQUIRE(rig.bus.set_motor_wire_faults(9, sim::WireFaults{}));
      lossy_until = std::numeric_limits<std::int64_t>::max();
    }
    offline_seen = offline_seen || rig.status(0).lifecycle == Lifecycle::offline;
    for (const auto& got : rig.results) {
      if (got.tag == r.tag && got.status != AdminStatus::progress) {
        result = got;
      }
    }
  }
  REQUIRE(result);
  CHECK(result->status == AdminStatus::ok);
  CHECK(result->detail == AdminDetail::id_found_late);
  CHECK_THAT(core::describe(*result, "hip"), Catch::Contains("now answers as id 9") && Catch::Contains("was lost"));
  CHECK(result->uid == uid);
  CHECK(rig.status(0).can_id == 9);
  CHECK(rig.loop->current_id(0) == 9);
  CHECK_FALSE(offline_seen);
  rig.run(100 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::disabled);
}
