// SPDX-License-Identifier: Apache-2.0
#pragma once

// A client's or the daemon's DDS Security identity from a keystore: its files,
// checked, and the role its certificate was made for.

#include <ctime>
#include <filesystem>
#include <string>

#include "robstride/dds/access_policy.hpp"
#include "robstride/dds/security_files.hpp"

namespace robstride::security {

struct Identity {
  std::string name;
  dds::Role role = dds::Role::observer;
  dds::SecurityFiles files;
  std::string not_after;  // the certificate's end, "YYYY-MM-DDTHH:MM:SS" UTC
  [[nodiscard]] std::string request_partition() const { return dds::request_partition(role, name); }
  // Whole days until the certificate ends (negative once it has).
  [[nodiscard]] long days_left(std::time_t now = std::time(nullptr)) const;
};

// An identity that ends within this many days is warned about at every start.
inline constexpr long kExpiryWarningDays = 30;

// $ROS_SECURITY_KEYSTORE when set, else /etc/robstrided/keystore.
std::filesystem::path default_keystore();

// NAME's identity in `keystore`, after check_identity; throws KeystoreError naming every problem.
Identity load_identity(const std::filesystem::path& keystore, const std::string& name);

}  // namespace robstride::security
