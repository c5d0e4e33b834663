// SPDX-License-Identifier: Apache-2.0
#include "robstride/security/smime.hpp"

#include <openssl/pem.h>
#include <openssl/x509v3.h>

#include "openssl_handles.hpp"

namespace robstride::security {

using namespace detail;

std::string sign_document(const std::string& document, const PemPair& signer) {
  const Bio cert_bio = memory_bio(signer.certificate);
  const Cert cert(PEM_read_bio_X509(cert_bio.get(), nullptr, nullptr, nullptr));
  require(cert != nullptr, "reading the signing certificate");
  const Bio key_bio = memory_bio(signer.private_key);
  const Key key(PEM_read_bio_PrivateKey(key_bio.get(), nullptr, nullptr, nullptr));
  require(key != nullptr, "reading the signing key");
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  const Bio content = memory_bio(document);
  const Pkcs7 p7(PKCS7_sign(cert.get(), key.get(), nullptr, content.get(), flags));
  require(p7 != nullptr, "signing the document");
  const Bio out = output_bio();
  const Bio again = memory_bio(document);
  require(SMIME_write_PKCS7(out.get(), p7.get(), again.get(), flags) == 1, "writing the S/MIME document");
  return bio_text(out.get());
}

Verified verify_document(const std::string& smime, const std::string& ca_pem) {
  const Bio ca_bio = memory_bio(ca_pem);
  const Cert ca(PEM_read_bio_X509(ca_bio.get(), nullptr, nullptr, nullptr));
  if (ca == nullptr) {
    ERR_clear_error();
    return {false, "the CA file holds no PEM certificate"};
  }
  const Bio in = memory_bio(smime);
  BIO* content = nullptr;
  const Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content));
  const Bio content_owner(content);
  if (p7 == nullptr) {
    ERR_clear_error();
    return {false, "it is not an S/MIME signed document"};
  }
  const Store store(X509_STORE_new());
  require(store != nullptr && X509_STORE_add_cert(store.get(), ca.get()) == 1, "X509_STORE_add_cert");
  X509_STORE_set_purpose(store.get(), X509_PURPOSE_ANY);
  const Bio out = output_bio();
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) {
    return {false, "its signature does not verify against the permissions CA: " + openssl_errors()};
  }
  return {true, bio_text(out.get())};
}

}  // namespace robstride::security
