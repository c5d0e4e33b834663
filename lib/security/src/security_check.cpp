// SPDX-License-Identifier: Apache-2.0
#include "robstride/security/security_check.hpp"

#include <fmt/format.h>
#include <openssl/pem.h>
#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <optional>
#include <sstream>

#include "openssl_handles.hpp"
#include "robstride/security/certificates.hpp"
#include "robstride/security/documents.hpp"
#include "robstride/security/smime.hpp"

namespace robstride::security {

using namespace detail;
namespace fs = std::filesystem;

namespace {

std::optional<std::string> read_file(const fs::path& path, std::vector<std::string>& problems, const char* what) {
  std::ifstream in(path);
  if (!in) {
    problems.push_back(fmt::format("{} {}: cannot be read ({}); check the path and that this user may read it", what,
                                   path.string(), fs::exists(path) ? "permission denied" : "no such file"));
    return std::nullopt;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

Cert parse_cert(const std::string& pem) {
  const Bio bio = memory_bio(pem);
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  ERR_clear_error();
  return cert;
}

std::string utc_text(std::time_t t) {
  std::tm parts{};
  return gmtime_r(&t, &parts) != nullptr ? security::utc_text(parts) : "?";
}

std::string without_spaces(std::string text) {
  std::erase(text, ' ');
  return text;
}

void check_chain(X509* cert, X509* ca, const fs::path& cert_path, const fs::path& ca_path, std::time_t now,
                 std::vector<std::string>& problems) {
  const Store store(X509_STORE_new());
  const StoreContext context(X509_STORE_CTX_new());
  require(store && context && X509_STORE_add_cert(store.get(), ca) == 1, "X509_STORE");
  require(X509_STORE_CTX_init(context.get(), store.get(), cert, nullptr) == 1, "X509_STORE_CTX_init");
  X509_STORE_CTX_set_time(context.get(), 0, now);
  if (X509_verify_cert(context.get()) == 1) {
    return;
  }
  ERR_clear_error();
  const int error = X509_STORE_CTX_get_error(context.get());
  const auto facts = certificate_facts([cert] {
    const Bio bio = output_bio();
    PEM_write_bio_X509(bio.get(), cert);
    return bio_text(bio.get());
  }());
  switch (error) {
    case X509_V_ERR_CERT_HAS_EXPIRED:
      problems.push_back(
          fmt::format("certificate {} expired on {} UTC; make a new identity (robstridectl security "
                      "add NAME --role ROLE) and retire this one",
                      cert_path.string(), facts ? facts->not_after : "?"));
      break;
    case X509_V_ERR_CERT_NOT_YET_VALID:
      problems.push_back(fmt::format("certificate {} is not valid before {} UTC; is this computer's clock right?",
                                     cert_path.string(), facts ? facts->not_before : "?"));
      break;
    case X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY:
    case X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT:
    case X509_V_ERR_CERT_SIGNATURE_FAILURE:
    case X509_V_ERR_DEPTH_ZERO_SELF_SIGNED_CERT:
      problems.push_back(
          fmt::format("certificate {} (issuer {}) is not signed by the identity CA {}: it belongs to "
                      "another keystore; add the identity to this keystore instead",
                      cert_path.string(), facts ? facts->issuer : "?", ca_path.string()));
      break;
    default:
      problems.push_back(fmt::format("certificate {} does not verify against the identity CA {}: {}",
                                     cert_path.string(), ca_path.string(), X509_verify_cert_error_string(error)));
  }
}

void check_key(const fs::path& path, const std::string& pem, X509* cert, std::vector<std::string>& problems) {
  struct stat info {};
  if (::stat(path.c_str(), &info) == 0 && (info.st_mode & S_IRWXO) != 0) {
    problems.push_back(
        fmt::format("private key {} is open to every user (mode {:04o}); chmod 600 (or 640 for the "
                    "service group) it",
                    path.string(), info.st_mode & 07777));
  }
  const Bio bio = memory_bio(pem);
  const Key key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  ERR_clear_error();
  if (key == nullptr) {
    problems.push_back(fmt::format("private key {} is not a PEM private key", path.string()));
    return;
  }
  if (cert != nullptr && X509_check_private_key(cert, key.get()) != 1) {
    ERR_clear_error();
    problems.push_back(fmt::format("private key {} is not the key of the certificate beside it", path.string()));
  }
}

std::optional<std::string> verified(const fs::path& path, const std::optional<std::string>& text,
                                    const std::optional<std::string>& ca_pem, const char* what,
                                    std::vector<std::string>& problems) {
  if (!text || !ca_pem) {
    return std::nullopt;
  }
  const Verified result = verify_document(*text, *ca_pem);
  if (!result.ok) {
    problems.push_back(
        fmt::format("{} {}: {}; sign it again with the keystore's permissions CA", what, path.string(), result.text));
    return std::nullopt;
  }
  return result.text;
}

void check_grant(const fs::path& path, const std::string& permissions, const std::string& subject, std::time_t now,
                 std::vector<std::string>& problems) {
  const auto granted = element_text(permissions, "subject_name");
  if (!granted) {
    problems.push_back(fmt::format("permissions {} grant no subject_name", path.string()));
    return;
  }
  if (!subject.empty() && without_spaces(*granted) != without_spaces(subject)) {
    problems.push_back(
        fmt::format("permissions {} are for '{}', but the certificate is '{}'; they belong to "
                    "another identity",
                    path.string(), *granted, subject));
  }
  const std::string today = utc_text(now);
  const auto not_after = element_text(permissions, "not_after");
  const auto not_before = element_text(permissions, "not_before");
  if (not_after && *not_after <= today) {
    problems.push_back(
        fmt::format("permissions {} expired on {} UTC; add the identity again", path.string(), *not_after));
  }
  if (not_before && *not_before > today) {
    problems.push_back(fmt::format("permissions {} are not valid before {} UTC; is this computer's clock right?",
                                   path.string(), *not_before));
  }
}

}  // namespace

IdentityReport check_identity(const dds::SecurityFiles& files, std::time_t now) {
  IdentityReport report;
  auto& problems = report.problems;
  const auto identity_ca_pem = read_file(files.identity_ca, problems, "identity CA");
  const auto cert_pem = read_file(files.certificate, problems, "certificate");
  const auto key_pem = read_file(files.private_key, problems, "private key");
  const auto governance = read_file(files.governance, problems, "governance");
  const auto permissions_ca_pem = read_file(files.permissions_ca, problems, "permissions CA");
  const auto permissions = read_file(files.permissions, problems, "permissions");

  const Cert identity_ca = identity_ca_pem ? parse_cert(*identity_ca_pem) : nullptr;
  if (identity_ca_pem && !identity_ca) {
    problems.push_back(fmt::format("identity CA {} is not a PEM certificate", files.identity_ca.string()));
  }
  const Cert cert = cert_pem ? parse_cert(*cert_pem) : nullptr;
  if (cert_pem && !cert) {
    problems.push_back(fmt::format("certificate {} is not a PEM certificate", files.certificate.string()));
  }
  if (cert) {
    const auto facts = certificate_facts(*cert_pem);
    report.subject = facts->subject;
    report.name = facts->common_name;
    report.role = facts->unit;
    report.not_after = facts->not_after;
  }
  if (cert && identity_ca) {
    check_chain(cert.get(), identity_ca.get(), files.certificate, files.identity_ca, now, problems);
  }
  if (key_pem) {
    check_key(files.private_key, *key_pem, cert.get(), problems);
  }
  if (permissions_ca_pem && !parse_cert(*permissions_ca_pem)) {
    problems.push_back(fmt::format("permissions CA {} is not a PEM certificate", files.permissions_ca.string()));
  }
  verified(files.governance, governance, permissions_ca_pem, "governance", problems);
  if (const auto granted = verified(files.permissions, permissions, permissions_ca_pem, "permissions", problems)) {
    check_grant(files.permissions, *granted, report.subject, now, problems);
  }
  return report;
}

}  // namespace robstride::security
