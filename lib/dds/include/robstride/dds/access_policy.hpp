// SPDX-License-Identifier: Apache-2.0
#pragma once

// Who may send what, when DDS Security is on (docs/security.md). Access
// control decides per topic; the request topic carries operations of very
// different weight, so each role writes its requests in a partition of its
// own, "robstride.<role>.<identity>", which only that identity's signed
// permissions allow. The daemon reads the partition of each request's writer
// and checks the operation against the role.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace robstride::dds {

enum class Role : std::uint8_t { daemon, controller, operator_role, observer };

std::string_view role_name(Role role);
std::optional<Role> parse_role(std::string_view name);

// An identity's name: 1 to 40 of [A-Za-z0-9_-], so it is a file name, a certificate CN and part of a partition.
bool valid_identity_name(std::string_view name);

// The partition a secured client writes its requests in.
std::string request_partition(Role role, std::string_view identity);
// The partition the secured daemon's request reader listens to: every role's.
inline constexpr const char* kRequestPartitions = "robstride.*";

struct RequestSender {
  Role role;
  std::string identity;
};
// The sender a request partition names; nullopt for anything else (a wildcard, the daemon's role, junk).
std::optional<RequestSender> parse_request_partition(std::string_view partition);

// Empty when `role` may send request op `op` (with `store` as asked); otherwise why not, naming the role.
std::string request_refusal(Role role, std::uint8_t op, bool store);

}  // namespace robstride::dds
