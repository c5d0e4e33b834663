// SPDX-License-Identifier: Apache-2.0
#include "robstride/dds/access_policy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>

#include "robstride/dds/wire.hpp"

namespace robstride::dds {

namespace {

constexpr std::string_view kPartitionHead = "robstride.";
constexpr std::size_t kMaxIdentityName = 40;

// What a controller may send besides what anyone may: running its motors, nothing kept. An
// allow-list, so an op added later is an operator's until someone decides otherwise.
bool controller_may(std::uint8_t op) {
  switch (op) {
    case robstride_msgs_msg_dds__Request_Constants_OP_ENABLE:
    case robstride_msgs_msg_dds__Request_Constants_OP_DISABLE:
    case robstride_msgs_msg_dds__Request_Constants_OP_CLEAR_FAULT:
    case robstride_msgs_msg_dds__Request_Constants_OP_SET_MODE:
      return true;
    default:
      return false;
  }
}

// What any authenticated role may send: stopping everything, and reading.
bool anyone(std::uint8_t op) {
  return op == wire::kOpEstop || op == robstride_msgs_msg_dds__Request_Constants_OP_PARAM_GET ||
         op == robstride_msgs_msg_dds__Request_Constants_OP_VERSION;
}

std::string op_text(std::uint8_t op) {
  if (op == wire::kOpEstop) {
    return "an e-stop";
  }
  if (op == wire::kOpEstopRelease) {
    return "an e-stop release";
  }
  const auto admin = wire::admin_op(op);
  return admin ? fmt::format("'{}'", core::admin_op_name(*admin)) : fmt::format("op {}", op);
}

}  // namespace

std::string_view role_name(Role role) {
  switch (role) {
    case Role::daemon:
      return "daemon";
    case Role::controller:
      return "controller";
    case Role::operator_role:
      return "operator";
    case Role::observer:
      return "observer";
  }
  return "?";
}

std::optional<Role> parse_role(std::string_view name) {
  for (const Role role : {Role::daemon, Role::controller, Role::operator_role, Role::observer}) {
    if (role_name(role) == name) {
      return role;
    }
  }
  return std::nullopt;
}

bool valid_identity_name(std::string_view name) {
  return !name.empty() && name.size() <= kMaxIdentityName && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
  });
}

std::string request_partition(Role role, std::string_view identity) {
  return fmt::format("{}{}.{}", kPartitionHead, role_name(role), identity);
}

std::optional<RequestSender> parse_request_partition(std::string_view partition) {
  if (!partition.starts_with(kPartitionHead)) {
    return std::nullopt;
  }
  const std::string_view rest = partition.substr(kPartitionHead.size());
  const auto dot = rest.find('.');
  if (dot == std::string_view::npos) {
    return std::nullopt;
  }
  const auto role = parse_role(rest.substr(0, dot));
  const std::string_view identity = rest.substr(dot + 1);
  if (!role || *role == Role::daemon || !valid_identity_name(identity)) {
    return std::nullopt;
  }
  return RequestSender{*role, std::string(identity)};
}

std::string request_refusal(Role role, std::uint8_t op, bool store) {
  const bool allowed = role == Role::operator_role || (anyone(op) && !store) ||
                       (role == Role::controller && controller_may(op) && !store);
  if (allowed) {
    return {};
  }
  const std::string what = fmt::format("{}{}", op_text(op), store && op != wire::kOpEstopRelease ? " with store" : "");
  if (role == Role::controller) {
    return fmt::format(
        "role controller may not send {}: only an operator identity may (release, zero, store, "
        "set-id, set-protocol, parameter writes, scan); ask one (robstridectl --identity OPERATOR ...)",
        what);
  }
  return fmt::format(
      "role {} may send only an e-stop and parameter reads, not {}; use a controller or operator "
      "identity",
      role_name(role), what);
}

}  // namespace robstride::dds
