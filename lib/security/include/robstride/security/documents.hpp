// SPDX-License-Identifier: Apache-2.0
#pragma once

// The governance and permissions documents of a robstride keystore
// (docs/security.md explains every rule).

#include <optional>
#include <string>
#include <string_view>

#include "robstride/dds/access_policy.hpp"

namespace robstride::security {

// How the payload and metadata of every robstride topic are protected on the wire.
enum class Protection { sign, encrypt };
std::string_view protection_name(Protection protection);
std::optional<Protection> parse_protection(std::string_view name);

// Discovery and liveliness encrypted, no unauthenticated participant, access control on every
// topic under `prefix`; other topics (ROS 2's own) authenticated but not access-controlled.
std::string governance_xml(const std::string& prefix, Protection protection);

struct Grant {
  std::string identity;  // the keystore name, also the certificate's CN
  std::string subject;   // the certificate's subject, RFC 2253
  dds::Role role;
  std::string not_before, not_after;  // "YYYY-MM-DDTHH:MM:SS", UTC
};
// What `grant.role` may publish and subscribe to under `prefix`, for this one subject.
std::string permissions_xml(const Grant& grant, const std::string& prefix);

// The text between <tag> and </tag> in a document, first occurrence.
std::optional<std::string> element_text(std::string_view document, std::string_view tag);

}  // namespace robstride::security
