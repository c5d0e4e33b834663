// SPDX-License-Identifier: Apache-2.0
// The daemon's own requests (a reload's limits) wait for a full bus queue instead of being dropped,
// and the newest one for a motor is the one that arrives.
#include <catch2/catch.hpp>

#include "robstride/dds/own_requests.hpp"

using robstride::core::AdminOp;
using robstride::core::AdminRequest;
using robstride::dds::OwnRequests;

namespace {

AdminRequest limits_for(std::uint8_t motor, float torque) {
  AdminRequest r;
  r.op = AdminOp::set_limits;
  r.motor = motor;
  r.limits.torque = torque;
  return r;
}

struct Bus {
  bool full = false;
  std::vector<std::pair<std::size_t, AdminRequest>> taken;
  int refusals_reported = 0;

  void offer(OwnRequests& own) {
    own.submit_waiting(
        [this](std::size_t bus, const AdminRequest& r) {
          if (full) {
            return false;
          }
          taken.emplace_back(bus, r);
          return true;
        },
        [this](const OwnRequests::Waiting&) { ++refusals_reported; });
  }
};

}  // namespace

TEST_CASE("a reload's limits refused by a full bus queue are offered again, not dropped") {
  OwnRequests own;
  Bus bus;
  bus.full = true;
  own.add(0, limits_for(0, 1.0F));
  own.add(1, limits_for(0, 2.0F));
  bus.offer(own);
  bus.offer(own);
  CHECK(bus.taken.empty());
  CHECK(own.waiting() == 2);
  CHECK(bus.refusals_reported == 2);  // once each, not once per offer
  bus.full = false;
  bus.offer(own);
  REQUIRE(bus.taken.size() == 2);
  CHECK(bus.taken[0].first == 0);
  CHECK(bus.taken[0].second.limits.torque == 1.0F);
  CHECK(bus.taken[1].first == 1);
  CHECK(own.waiting() == 0);
}

TEST_CASE("a newer reload of a motor replaces the one still waiting, other motors keep theirs") {
  OwnRequests own;
  Bus bus;
  bus.full = true;
  own.add(0, limits_for(0, 1.0F));
  own.add(0, limits_for(1, 5.0F));
  bus.offer(own);
  own.add(0, limits_for(0, 0.5F));  // lowered again while the first still waits
  own.add(0, limits_for(0, 0.25F));
  CHECK(own.waiting() == 2);
  bus.full = false;
  bus.offer(own);
  REQUIRE(bus.taken.size() == 2);
  CHECK(bus.taken[0].second.motor == 1);
  CHECK(bus.taken[1].second.motor == 0);
  CHECK(bus.taken[1].second.limits.torque == 0.25F);  // the newest, offered after the older motor's
  CHECK(bus.refusals_reported == 2);
}

TEST_CASE("what waits is bounded by the motors, however many reloads arrive") {
  OwnRequests own;
  Bus bus;
  bus.full = true;
  for (int reload = 0; reload < 1000; ++reload) {
    for (std::uint8_t motor = 0; motor < 4; ++motor) {
      own.add(0, limits_for(motor, static_cast<float>(reload)));
    }
    bus.offer(own);
  }
  CHECK(own.waiting() == 4);
  bus.full = false;
  bus.offer(own);
  REQUIRE(bus.taken.size() == 4);
  for (const auto& [b, r] : bus.taken) {
    CHECK(r.limits.torque == 999.0F);
  }
}
