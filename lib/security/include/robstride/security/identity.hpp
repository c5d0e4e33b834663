#pragma once

// A client's or the daemon's DDS Security identity from a keystore: its files,
// checked, and the role its certificate was made for.

#include <filesystem>
#include <string>

#include "robstride/dds/access_policy.hpp"
#include "robstride/dds/security_files.hpp"

namespace robstride::security {

struct Identity {
  std::string name;
  dds::Role role = dds::Role::observer;
  dds::SecurityFiles files;
  [[nodiscard]] std::string request_partition() const { return dds::request_partition(role, name); }
};

// $ROS_SECURITY_KEYSTORE when set, else /etc/robstrided/keystore.
std::filesystem::path default_keystore();

// NAME's identity in `keystore`, after check_identity; throws KeystoreError naming every problem.
Identity load_identity(const std::filesystem::path& keystore, const std::string& name);

}  // namespace robstride::security
