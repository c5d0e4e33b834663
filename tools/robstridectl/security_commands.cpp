// SPDX-License-Identifier: Apache-2.0
#include "security_commands.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <filesystem>
#include <ostream>

#include "client_types.hpp"
#include "exit_codes.hpp"
#include "robstride/security/identity.hpp"
#include "robstride/security/security_check.hpp"

namespace robstridectl {

namespace security = robstride::security;
namespace dds = robstride::dds;
namespace fs = std::filesystem;

namespace {

security::Validity validity_days(int days) {
  security::Validity validity;
  validity.not_after = std::chrono::hours(24) * days;
  return validity;
}

std::string absolute_text(const fs::path& path) { return fs::absolute(path).lexically_normal().string(); }

}  // namespace

int run_security_init(const SecurityInitOptions& options, std::ostream& out, std::ostream& err) {
  const auto protection = security::parse_protection(options.protection);
  if (!protection) {
    err << fmt::format("robstridectl security init: --protection {}: use sign or encrypt\n", options.protection);
    return kExitUsage;
  }
  if (options.prefix.empty() || options.prefix.back() != '/') {
    err << fmt::format("robstridectl security init: --prefix {}: must end with '/', e.g. rt/robstride/\n",
                       options.prefix);
    return kExitUsage;
  }
  try {
    security::init_keystore(options.dir,
                            security::KeystoreOptions{options.prefix, *protection, validity_days(options.days)});
  } catch (const std::exception& e) {
    err << "robstridectl security init: " << e.what() << '\n';
    return kExitMotorError;
  }
  out << fmt::format(
      "keystore {}: CA, governance ({} every topic under {}) and the daemon's identity '{}'\n"
      "next: robstridectl --keystore {} security add NAME --role controller|operator|observer\n",
      absolute_text(options.dir), options.protection == "sign" ? "signing" : "encrypting", options.prefix,
      security::kDaemonIdentity, absolute_text(options.dir));
  return kExitOk;
}

int run_security_add(const std::string& keystore, const std::string& name, const std::string& role_text, int days,
                     std::ostream& out, std::ostream& err) {
  const auto role = dds::parse_role(role_text);
  if (!role || *role == dds::Role::daemon) {
    err << fmt::format(
        "robstridectl security add: --role {}: use controller, operator or observer (the daemon's "
        "identity comes with security init)\n",
        role_text);
    return kExitUsage;
  }
  try {
    security::add_identity(keystore, name, *role, validity_days(days));
  } catch (const std::exception& e) {
    err << "robstridectl security add: " << e.what() << '\n';
    return kExitMotorError;
  }
  out << fmt::format(
      "identity {} ({}) in {}; use it with robstridectl --keystore {} --identity {} ..., or from "
      "ROS 2 with ROS_SECURITY_KEYSTORE={} ROS_SECURITY_ENCLAVE=/{}\n",
      name, role_text, absolute_text(dds::enclave_dir(keystore, name)), absolute_text(keystore), name,
      absolute_text(keystore), name);
  return kExitOk;
}

int run_security_check(const std::string& keystore, const std::string& name, std::ostream& out, std::ostream& err) {
  const security::IdentityReport report = security::check_identity(dds::enclave_files(keystore, name));
  if (!report.problems.empty()) {
    for (const auto& problem : report.problems) {
      err << "robstridectl security check: " << problem << '\n';
    }
    return kExitMotorError;
  }
  out << fmt::format("identity {}: {} (role {}), valid until {} UTC; every file checks out\n", name, report.subject,
                     report.role, report.not_after);
  return kExitOk;
}

int run_security_xml(const std::string& keystore, const std::string& name, std::ostream& out, std::ostream& err) {
  const dds::SecurityFiles f = dds::enclave_files(fs::absolute(keystore), name);
  const security::IdentityReport report = security::check_identity(f);
  for (const auto& problem : report.problems) {
    err << "robstridectl security xml: " << problem << '\n';
  }
  if (!report.problems.empty()) {
    return kExitMotorError;
  }
  const fs::path plugins = dds::security_plugin_dir();
  const auto library = [&plugins](const char* file, const char* init, const char* finalize) {
    return fmt::format(R"(<Library path="{}" initFunction="{}" finalizeFunction="{}"/>)", (plugins / file).string(),
                       init, finalize);
  };
  out << fmt::format(R"(<CycloneDDS><Domain id="any"><Security>
  <Authentication>{}
    <IdentityCA>file:{}</IdentityCA>
    <IdentityCertificate>file:{}</IdentityCertificate>
    <PrivateKey>file:{}</PrivateKey>
  </Authentication>
  <AccessControl>{}
    <Governance>file:{}</Governance>
    <PermissionsCA>file:{}</PermissionsCA>
    <Permissions>file:{}</Permissions>
  </AccessControl>
  <Cryptographic>{}</Cryptographic>
</Security></Domain></CycloneDDS>
)",
                     library("libdds_security_auth.so", "init_authentication", "finalize_authentication"),
                     f.identity_ca.string(), f.certificate.string(), f.private_key.string(),
                     library("libdds_security_ac.so", "init_access_control", "finalize_access_control"),
                     f.governance.string(), f.permissions_ca.string(), f.permissions.string(),
                     library("libdds_security_crypto.so", "init_crypto", "finalize_crypto"));
  return kExitOk;
}

}  // namespace robstridectl
