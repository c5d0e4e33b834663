// SPDX-License-Identifier: Apache-2.0
#pragma once

// The six files a DDS Security participant is made of, as an SROS2 keystore
// lays them out (docs/security.md): KEYSTORE/enclaves/NAME/{cert.pem, key.pem,
// identity_ca.cert.pem, permissions_ca.cert.pem, governance.p7s, permissions.p7s}.

#include <filesystem>
#include <string>

namespace robstride::dds {

struct SecurityFiles {
  std::filesystem::path identity_ca;
  std::filesystem::path certificate;
  std::filesystem::path private_key;
  std::filesystem::path governance;
  std::filesystem::path permissions_ca;
  std::filesystem::path permissions;
};

std::filesystem::path enclave_dir(const std::filesystem::path& keystore, const std::string& identity);
SecurityFiles enclave_files(const std::filesystem::path& keystore, const std::string& identity);

// Where Cyclone's builtin security plugins (libdds_security_{auth,ac,crypto}.so) are: the
// directory found at build time (Debian: /usr/lib/<arch>/libddsc0debian, which is not on the
// loader's path), named by full path so that an installed binary loads them too.
std::filesystem::path security_plugin_dir();

}  // namespace robstride::dds
