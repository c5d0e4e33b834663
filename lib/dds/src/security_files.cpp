// SPDX-License-Identifier: Apache-2.0
#include "robstride/dds/security_files.hpp"

namespace robstride::dds {

std::filesystem::path enclave_dir(const std::filesystem::path& keystore, const std::string& identity) {
  return keystore / "enclaves" / identity;
}

SecurityFiles enclave_files(const std::filesystem::path& keystore, const std::string& identity) {
  const std::filesystem::path dir = enclave_dir(keystore, identity);
  return SecurityFiles{dir / "identity_ca.cert.pem",    dir / "cert.pem",       dir / "key.pem", dir / "governance.p7s",
                       dir / "permissions_ca.cert.pem", dir / "permissions.p7s"};
}

std::filesystem::path security_plugin_dir() { return ROBSTRIDE_DDS_SECURITY_PLUGIN_DIR; }

}  // namespace robstride::dds
