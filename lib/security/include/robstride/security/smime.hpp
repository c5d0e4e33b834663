// SPDX-License-Identifier: Apache-2.0
#pragma once

// S/MIME signatures over governance and permissions documents, as the DDS
// Security builtin access-control plugin reads them (clear-signed, text).

#include <string>

#include "robstride/security/certificates.hpp"

namespace robstride::security {

std::string sign_document(const std::string& document, const PemPair& signer);

struct Verified {
  bool ok = false;
  std::string text;  // the signed document when ok; why not otherwise
};
// Checks that `smime` is signed by the certificate authority `ca_pem`.
Verified verify_document(const std::string& smime, const std::string& ca_pem);

}  // namespace robstride::security
