// SPDX-License-Identifier: Apache-2.0
#include "robstride/security/certificates.hpp"

#include <openssl/bn.h>
#include <openssl/pem.h>
#include <openssl/rand.h>
#include <openssl/x509v3.h>

#include <ctime>

#include "openssl_handles.hpp"

namespace robstride::security {

using namespace detail;

namespace {

Key new_key() {
  Key key(EVP_EC_gen("P-256"));
  require(key != nullptr, "generating a P-256 key");
  return key;
}

Key read_key(const std::string& pem) {
  const Bio bio = memory_bio(pem);
  Key key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  require(key != nullptr, "reading the CA's private key");
  return key;
}

Cert read_cert(const std::string& pem) {
  const Bio bio = memory_bio(pem);
  return Cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
}

std::string key_pem(EVP_PKEY* key) {
  const Bio bio = output_bio();
  require(PEM_write_bio_PrivateKey(bio.get(), key, nullptr, nullptr, 0, nullptr, nullptr) == 1, "writing a key");
  return bio_text(bio.get());
}

std::string cert_pem(X509* cert) {
  const Bio bio = output_bio();
  require(PEM_write_bio_X509(bio.get(), cert) == 1, "writing a certificate");
  return bio_text(bio.get());
}

void add_name_entry(X509_NAME* name, const char* field, const std::string& value) {
  require(X509_NAME_add_entry_by_txt(name, field, MBSTRING_UTF8, reinterpret_cast<const unsigned char*>(value.c_str()),
                                     -1, -1, 0) == 1,
          std::string("setting the certificate's ") + field);
}

void add_extension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX context;
  X509V3_set_ctx(&context, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* extension = X509V3_EXT_conf_nid(nullptr, &context, nid, value);
  require(extension != nullptr, std::string("making the extension ") + value);
  const int added = X509_add_ext(cert, extension, -1);
  X509_EXTENSION_free(extension);
  require(added == 1, std::string("adding the extension ") + value);
}

void set_random_serial(X509* cert) {
  unsigned char bytes[16];
  require(RAND_bytes(bytes, sizeof bytes) == 1, "drawing a serial number");
  bytes[0] &= 0x7F;  // positive
  BIGNUM* number = BN_bin2bn(bytes, sizeof bytes, nullptr);
  require(number != nullptr, "BN_bin2bn");
  const bool ok = BN_to_ASN1_INTEGER(number, X509_get_serialNumber(cert)) != nullptr;
  BN_free(number);
  require(ok, "setting the serial number");
}

// A certificate for `key` named `subject_fields`, signed by `issuer_key` (itself when issuer is null).
Cert make_cert(EVP_PKEY* key, const std::string& common_name, const std::string& unit, X509* issuer,
               EVP_PKEY* issuer_key, const Validity& validity) {
  Cert cert(X509_new());
  require(cert != nullptr, "X509_new");
  require(X509_set_version(cert.get(), 2) == 1, "X509_set_version");
  set_random_serial(cert.get());
  require(X509_gmtime_adj(X509_getm_notBefore(cert.get()), static_cast<long>(validity.not_before.count())) != nullptr,
          "setting notBefore");
  require(X509_gmtime_adj(X509_getm_notAfter(cert.get()), static_cast<long>(validity.not_after.count())) != nullptr,
          "setting notAfter");
  require(X509_set_pubkey(cert.get(), key) == 1, "X509_set_pubkey");
  X509_NAME* name = X509_get_subject_name(cert.get());
  add_name_entry(name, "O", "robstrided");
  if (!unit.empty()) {
    add_name_entry(name, "OU", unit);
  }
  add_name_entry(name, "CN", common_name);
  const bool self_signed = issuer == nullptr;
  require(X509_set_issuer_name(cert.get(), self_signed ? name : X509_get_subject_name(issuer)) == 1,
          "X509_set_issuer_name");
  X509* signer = self_signed ? cert.get() : issuer;
  if (self_signed) {
    add_extension(cert.get(), signer, NID_basic_constraints, "critical,CA:TRUE");
    add_extension(cert.get(), signer, NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
  } else {
    add_extension(cert.get(), signer, NID_basic_constraints, "critical,CA:FALSE");
    add_extension(cert.get(), signer, NID_key_usage, "critical,digitalSignature,keyAgreement");
  }
  add_extension(cert.get(), signer, NID_subject_key_identifier, "hash");
  require(X509_sign(cert.get(), self_signed ? key : issuer_key, EVP_sha256()) > 0, "signing the certificate");
  return cert;
}

std::string name_text(const X509_NAME* name, unsigned long flags) {
  const Bio bio = output_bio();
  X509_NAME_print_ex(bio.get(), name, 0, flags);
  return bio_text(bio.get());
}

std::string name_field(const X509_NAME* name, int nid) {
  const int index = X509_NAME_get_index_by_NID(name, nid, -1);
  if (index < 0) {
    return {};
  }
  const ASN1_STRING* data = X509_NAME_ENTRY_get_data(X509_NAME_get_entry(name, index));
  return {reinterpret_cast<const char*>(ASN1_STRING_get0_data(data)),
          static_cast<std::size_t>(ASN1_STRING_length(data))};
}

std::string time_text(const ASN1_TIME* time) {
  std::tm parts{};
  return ASN1_TIME_to_tm(time, &parts) == 1 ? utc_text(parts) : "?";
}

}  // namespace

std::string utc_text(const std::tm& time) {
  char buffer[32];
  return std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &time) > 0 ? std::string(buffer) : "?";
}

PemPair make_ca(const std::string& common_name, const Validity& validity) {
  const Key key = new_key();
  const Cert cert = make_cert(key.get(), common_name, "", nullptr, nullptr, validity);
  return PemPair{cert_pem(cert.get()), key_pem(key.get())};
}

PemPair make_identity(const PemPair& ca, const std::string& name, const std::string& role, const Validity& validity) {
  const Cert ca_cert = read_cert(ca.certificate);
  require(ca_cert != nullptr, "reading the CA certificate");
  const Key ca_key = read_key(ca.private_key);
  const Key key = new_key();
  const Cert cert = make_cert(key.get(), name, role, ca_cert.get(), ca_key.get(), validity);
  return PemPair{cert_pem(cert.get()), key_pem(key.get())};
}

std::optional<CertificateFacts> certificate_facts(const std::string& pem) {
  const Cert cert = read_cert(pem);
  if (cert == nullptr) {
    ERR_clear_error();
    return std::nullopt;
  }
  const X509_NAME* subject = X509_get_subject_name(cert.get());
  return CertificateFacts{name_text(subject, XN_FLAG_RFC2253),
                          name_field(subject, NID_commonName),
                          name_field(subject, NID_organizationalUnitName),
                          name_text(X509_get_issuer_name(cert.get()), XN_FLAG_RFC2253),
                          time_text(X509_get0_notBefore(cert.get())),
                          time_text(X509_get0_notAfter(cert.get()))};
}

}  // namespace robstride::security
