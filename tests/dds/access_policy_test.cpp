// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include "robstride/dds/access_policy.hpp"
#include "robstride/dds/wire.hpp"

using namespace robstride::dds;

namespace {

constexpr std::uint8_t kGet = robstride_msgs_msg_dds__Request_Constants_OP_PARAM_GET;
constexpr std::uint8_t kSet = robstride_msgs_msg_dds__Request_Constants_OP_PARAM_SET;
constexpr std::uint8_t kZero = robstride_msgs_msg_dds__Request_Constants_OP_ZERO;
constexpr std::uint8_t kSave = robstride_msgs_msg_dds__Request_Constants_OP_SAVE;
constexpr std::uint8_t kEnable = robstride_msgs_msg_dds__Request_Constants_OP_ENABLE;
constexpr std::uint8_t kDisable = robstride_msgs_msg_dds__Request_Constants_OP_DISABLE;
constexpr std::uint8_t kClearFault = robstride_msgs_msg_dds__Request_Constants_OP_CLEAR_FAULT;
constexpr std::uint8_t kSetMode = robstride_msgs_msg_dds__Request_Constants_OP_SET_MODE;
constexpr std::uint8_t kSetId = robstride_msgs_msg_dds__Request_Constants_OP_SET_ID;
constexpr std::uint8_t kScan = robstride_msgs_msg_dds__Request_Constants_OP_SCAN;
constexpr std::uint8_t kSetProtocol = robstride_msgs_msg_dds__Request_Constants_OP_SET_PROTOCOL;

bool allowed(Role role, std::uint8_t op, bool store = false) { return request_refusal(role, op, store).empty(); }

}  // namespace

TEST_CASE(
    "any role may stop everything and read, only an operator may release, zero, store, set an id or protocol, or "
    "scan") {
  for (const Role role : {Role::observer, Role::controller, Role::operator_role}) {
    CHECK(allowed(role, wire::kOpEstop));
    CHECK(allowed(role, kGet));
  }
  for (const std::uint8_t op : {wire::kOpEstopRelease, kSet, kZero, kSave, kSetId, kSetProtocol, kScan}) {
    CHECK(allowed(Role::operator_role, op, true));
    CHECK_FALSE(allowed(Role::controller, op));
    CHECK_FALSE(allowed(Role::observer, op));
  }
}

TEST_CASE("a controller runs its motors but nothing it does is stored") {
  for (const std::uint8_t op : {kEnable, kDisable, kClearFault, kSetMode}) {
    CHECK(allowed(Role::controller, op));
    CHECK_FALSE(allowed(Role::observer, op));
  }
  CHECK_FALSE(allowed(Role::controller, kEnable, true));
  CHECK_FALSE(allowed(Role::controller, kZero, true));
}

TEST_CASE("a refusal names the role and what it may not send") {
  const std::string release = request_refusal(Role::controller, wire::kOpEstopRelease, false);
  CHECK_THAT(release,
             Catch::Contains("role controller") && Catch::Contains("e-stop release") && Catch::Contains("operator"));
  CHECK_THAT(request_refusal(Role::observer, kEnable, false),
             Catch::Contains("role observer") && Catch::Contains("'enable'"));
  CHECK_THAT(request_refusal(Role::controller, kZero, true), Catch::Contains("'zero' with store"));
}

TEST_CASE("the daemon's role sends no requests, and unknown ops are an operator's") {
  CHECK_FALSE(allowed(Role::daemon, kEnable));
  CHECK_FALSE(allowed(Role::controller, 77));
  CHECK(allowed(Role::operator_role, 77));  // the daemon then answers "unknown op"
}

TEST_CASE("a request partition names a client role and an identity, and nothing else parses") {
  const std::string partition = request_partition(Role::operator_role, "alice");
  CHECK(partition == "robstride.operator.alice");
  const auto sender = parse_request_partition(partition);
  REQUIRE(sender);
  CHECK(sender->role == Role::operator_role);
  CHECK(sender->identity == "alice");
  for (const char* junk :
       {"", "robstride.*", "robstride.operator.*", "robstride.operator.", "robstride.daemon.d", "robstride.root.alice",
        "other.operator.alice", "robstride.operator.al.ice", "robstride.operator", "robstride.operator.a?"}) {
    INFO(junk);
    CHECK_FALSE(parse_request_partition(junk));
  }
}

TEST_CASE("identity names are file names, CNs and partition parts") {
  CHECK(valid_identity_name("arm-ctl_2"));
  CHECK_FALSE(valid_identity_name(""));
  CHECK_FALSE(valid_identity_name("../etc"));
  CHECK_FALSE(valid_identity_name("a.b"));
  CHECK_FALSE(valid_identity_name("a*"));
  CHECK_FALSE(valid_identity_name(std::string(41, 'a')));
  CHECK(valid_identity_name(std::string(40, 'a')));
}
