// SPDX-License-Identifier: Apache-2.0
#pragma once

// An SROS2-layout keystore for robstride (docs/security.md):
//   DIR/public/{ca.cert.pem, identity_ca.cert.pem, permissions_ca.cert.pem}
//   DIR/private/{ca.key.pem, identity_ca.key.pem, permissions_ca.key.pem}     (0600)
//   DIR/enclaves/{governance.xml, governance.p7s}
//   DIR/enclaves/NAME/{cert.pem, key.pem (0600), identity_ca.cert.pem, permissions_ca.cert.pem,
//                      governance.p7s, permissions.xml, permissions.p7s}
// so a ROS 2 node joins with ROS_SECURITY_KEYSTORE=DIR and ROS_SECURITY_ENCLAVE=/NAME.

#include <filesystem>
#include <stdexcept>
#include <string>

#include "robstride/dds/access_policy.hpp"
#include "robstride/security/certificates.hpp"
#include "robstride/security/documents.hpp"

namespace robstride::security {

class KeystoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr const char* kDaemonIdentity = "robstrided";

struct KeystoreOptions {
  std::string prefix = "rt/robstride/";
  Protection protection = Protection::encrypt;
  Validity validity;
};

// Creates the keystore: its CA, the signed governance and the daemon's identity. DIR must not
// exist or be empty; nothing is overwritten, and an interrupted init leaves no keystore behind.
void init_keystore(const std::filesystem::path& dir, const KeystoreOptions& options);

// Adds identity NAME with `role`: its key, its certificate and its signed permissions. Refuses a
// name that exists; an interrupted add leaves no enclave behind.
void add_identity(const std::filesystem::path& dir, const std::string& name, dds::Role role,
                  const Validity& validity = {});

// The topic prefix the keystore's governance protects.
std::string keystore_prefix(const std::filesystem::path& dir);

}  // namespace robstride::security
