// SPDX-License-Identifier: Apache-2.0
#pragma once

namespace robstride::dds {

// The DDS domain every program of the project uses when no --domain is given: ROBSTRIDE_DOMAIN,
// as ROS 2's nodes use ROS_DOMAIN_ID (docs/dds-interface.md, "Choosing the domain"); 0 without
// it. robstrided's configuration (dds.domain) comes after both.
inline constexpr const char* kDomainVariable = "ROBSTRIDE_DOMAIN";
// The highest domain id DDSI's default port mapping (7400 + 250 × domain + offsets) keeps below 65536.
inline constexpr int kMaxDomain = 232;
inline constexpr const char* kDomainHelp = "DDS domain of the daemon (default: $ROBSTRIDE_DOMAIN, else 0)";

}  // namespace robstride::dds
