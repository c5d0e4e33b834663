// SPDX-License-Identifier: Apache-2.0
#pragma once

// Keys and X.509 certificates for a DDS Security keystore: ECDSA P-256 (the
// curve the DDS Security builtin plugins and SROS2 use), signed with SHA-256.

#include <chrono>
#include <ctime>
#include <optional>
#include <string>

namespace robstride::security {

struct PemPair {
  std::string certificate;
  std::string private_key;
};

// The validity window of a new certificate, relative to now.
struct Validity {
  std::chrono::seconds not_before{-std::chrono::hours(1)};  // an hour back, for clocks slightly behind
  std::chrono::seconds not_after{std::chrono::hours(24 * 3650)};
};

// A self-signed certificate authority "CN=<common_name>,O=robstrided".
PemPair make_ca(const std::string& common_name, const Validity& validity);
// An identity "CN=<name>,OU=<role>,O=robstrided" signed by the CA.
PemPair make_identity(const PemPair& ca, const std::string& name, const std::string& role, const Validity& validity);

// A certificate's subject as the DDS Security plugins compare it (RFC 2253, e.g.
// "CN=alice,OU=operator,O=robstrided"), and its validity as "YYYY-MM-DDTHH:MM:SS" (UTC).
struct CertificateFacts {
  std::string subject;
  std::string common_name;
  std::string unit;  // the OU: the role an identity was made for
  std::string issuer;
  std::string not_before;
  std::string not_after;
};
// nullopt when `pem` is not a certificate.
std::optional<CertificateFacts> certificate_facts(const std::string& pem);

// "YYYY-MM-DDTHH:MM:SS", the form of certificate and permissions validity here.
std::string utc_text(const std::tm& time);

}  // namespace robstride::security
