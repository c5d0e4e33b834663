// SPDX-License-Identifier: Apache-2.0
#include "robstride/security/identity.hpp"

#include <fmt/format.h>

#include <cstdlib>

#include "robstride/security/keystore.hpp"
#include "robstride/security/security_check.hpp"

namespace robstride::security {

std::filesystem::path default_keystore() {
  // NOLINTNEXTLINE(concurrency-mt-unsafe): read before threads start
  const char* from_ros = std::getenv("ROS_SECURITY_KEYSTORE");
  return from_ros != nullptr && *from_ros != '\0' ? std::filesystem::path(from_ros)
                                                  : std::filesystem::path("/etc/robstrided/keystore");
}

long Identity::days_left(std::time_t now) const {
  std::tm parts{};
  if (strptime(not_after.c_str(), "%Y-%m-%dT%H:%M:%S", &parts) == nullptr) {
    return 0;
  }
  constexpr long kSecondsPerDay = 86'400;
  return static_cast<long>(timegm(&parts) - now) / kSecondsPerDay;
}

Identity load_identity(const std::filesystem::path& keystore, const std::string& name) {
  if (!dds::valid_identity_name(name)) {
    throw KeystoreError(fmt::format("identity name '{}' must be 1 to 40 letters, digits, '_' or '-'", name));
  }
  if (!std::filesystem::is_directory(dds::enclave_dir(keystore, name))) {
    throw KeystoreError(fmt::format(
        "keystore {} has no identity {} (no directory {}); make the keystore with robstridectl security init {} "
        "and identities with robstridectl --keystore {} security add NAME --role ROLE",
        keystore.string(), name, dds::enclave_dir(keystore, name).string(), keystore.string(), keystore.string()));
  }
  Identity identity{name, dds::Role::observer, dds::enclave_files(keystore, name), {}};
  const IdentityReport report = check_identity(identity.files);
  if (!report.problems.empty()) {
    throw KeystoreError(fmt::format("identity {} in keystore {} cannot be used:\n  {}", name, keystore.string(),
                                    fmt::join(report.problems, "\n  ")));
  }
  const auto role = dds::parse_role(report.role);
  if (!role || report.name != name) {
    throw KeystoreError(
        fmt::format("certificate {} is '{}', not a robstride identity named {} with a role "
                    "(OU daemon, controller, operator or observer)",
                    identity.files.certificate.string(), report.subject, name));
  }
  identity.role = *role;
  identity.not_after = report.not_after;
  return identity;
}

}  // namespace robstride::security
