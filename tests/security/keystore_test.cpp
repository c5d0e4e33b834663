// SPDX-License-Identifier: Apache-2.0
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "robstride/security/identity.hpp"
#include "robstride/security/keystore.hpp"
#include "robstride/security/security_check.hpp"

using namespace robstride;
using namespace robstride::security;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "keystore_test.XXXXXX").string();
    path = ::mkdtemp(pattern.data());
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  TempDir(TempDir&&) = delete;
  TempDir& operator=(TempDir&&) = delete;
  ~TempDir() { fs::remove_all(path); }
  fs::path path;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

mode_t mode_of(const fs::path& path) {
  struct stat info {};
  REQUIRE(::stat(path.c_str(), &info) == 0);
  return info.st_mode & 07777;
}

std::string all(const IdentityReport& report) {
  std::string text;
  for (const auto& problem : report.problems) {
    text += problem + "\n";
  }
  return text;
}

}  // namespace

TEST_CASE("security init makes an SROS2 keystore with the daemon's identity, secrets 0600") {
  const TempDir tmp;
  const fs::path ks = tmp.path / "ks";
  init_keystore(ks, KeystoreOptions{});
  for (const char* file : {"public/ca.cert.pem", "public/identity_ca.cert.pem", "public/permissions_ca.cert.pem",
                           "private/ca.key.pem", "enclaves/governance.xml", "enclaves/governance.p7s"}) {
    INFO(file);
    CHECK(fs::exists(ks / file));
  }
  CHECK(mode_of(ks / "private") == 0700);
  CHECK(mode_of(ks / "private" / "ca.key.pem") == 0600);
  const dds::SecurityFiles daemon = dds::enclave_files(ks, kDaemonIdentity);
  CHECK(mode_of(daemon.private_key) == 0600);
  const IdentityReport report = check_identity(daemon);
  CHECK(all(report).empty());
  CHECK(report.role == "daemon");
  CHECK(report.subject == "CN=robstrided,OU=daemon,O=robstrided");
  const std::string governance = slurp(ks / "enclaves" / "governance.xml");
  CHECK_THAT(governance, Catch::Contains("<topic_expression>rt/robstride/*</topic_expression>") &&
                             Catch::Contains("<data_protection_kind>ENCRYPT</data_protection_kind>") &&
                             Catch::Contains("<allow_unauthenticated_participants>false"));
  CHECK(keystore_prefix(ks) == "rt/robstride/");
  for (const auto& entry : fs::directory_iterator(tmp.path)) {
    CHECK(entry.path().filename() == "ks");  // no staging directory left behind
  }
}

TEST_CASE("security init signs instead of encrypting when asked, under its own prefix") {
  const TempDir tmp;
  init_keystore(tmp.path / "ks", KeystoreOptions{"rt/arm/", Protection::sign, {}});
  const std::string governance = slurp(tmp.path / "ks" / "enclaves" / "governance.xml");
  CHECK_THAT(governance,
             Catch::Contains("<data_protection_kind>SIGN</data_protection_kind>") && Catch::Contains("rt/arm/*"));
  add_identity(tmp.path / "ks", "arm", dds::Role::controller);
  CHECK_THAT(slurp(tmp.path / "ks" / "enclaves" / "arm" / "permissions.xml"),
             Catch::Contains("<topic>rt/arm/command</topic>"));
}

TEST_CASE("security init never overwrites: a non-empty directory is refused and left as it was") {
  const TempDir tmp;
  fs::create_directory(tmp.path / "ks");
  std::ofstream(tmp.path / "ks" / "mine.txt") << "keep";
  CHECK_THROWS_WITH(init_keystore(tmp.path / "ks", KeystoreOptions{}), Catch::Contains("never overwritten"));
  CHECK(slurp(tmp.path / "ks" / "mine.txt") == "keep");
  CHECK_FALSE(fs::exists(tmp.path / "ks" / "private"));
  fs::create_directory(tmp.path / "empty");
  init_keystore(tmp.path / "empty", KeystoreOptions{});
  CHECK(fs::exists(tmp.path / "empty" / "enclaves" / kDaemonIdentity / "cert.pem"));
}

TEST_CASE("security add makes an identity its role's permissions allow, and never one twice") {
  const TempDir tmp;
  const fs::path ks = tmp.path / "ks";
  init_keystore(ks, KeystoreOptions{});
  add_identity(ks, "arm-ctl", dds::Role::controller);
  const Identity identity = load_identity(ks, "arm-ctl");
  CHECK(identity.role == dds::Role::controller);
  CHECK(identity.request_partition() == "robstride.controller.arm-ctl");
  CHECK(mode_of(identity.files.private_key) == 0600);
  const std::string permissions = slurp(ks / "enclaves" / "arm-ctl" / "permissions.xml");
  CHECK_THAT(permissions, Catch::Contains("<subject_name>CN=arm-ctl,OU=controller,O=robstrided</subject_name>") &&
                              Catch::Contains("<partition>robstride.controller.arm-ctl</partition>") &&
                              Catch::Contains("<default>DENY</default>"));
  const std::string key_before = slurp(identity.files.private_key);
  CHECK_THROWS_WITH(add_identity(ks, "arm-ctl", dds::Role::operator_role), Catch::Contains("never overwritten"));
  CHECK(slurp(identity.files.private_key) == key_before);
  CHECK_THROWS_WITH(add_identity(ks, "../evil", dds::Role::operator_role), Catch::Contains("letters, digits"));
  CHECK_FALSE(fs::exists(tmp.path / "evil"));
}

TEST_CASE("an observer may not publish commands, and may write requests only in its own partition") {
  const TempDir tmp;
  const fs::path ks = tmp.path / "ks";
  init_keystore(ks, KeystoreOptions{});
  add_identity(ks, "eyes", dds::Role::observer);
  const std::string permissions = slurp(ks / "enclaves" / "eyes" / "permissions.xml");
  CHECK_THAT(permissions, !Catch::Contains("rt/robstride/command"));
  CHECK_THAT(permissions, Catch::Contains("<partition>robstride.observer.eyes</partition>"));
  const std::string daemon = slurp(ks / "enclaves" / kDaemonIdentity / "permissions.xml");
  CHECK_THAT(daemon, Catch::Contains("<partition>robstride.*</partition>"));
}

TEST_CASE("an expired identity is named expired, with the date and the remedy") {
  const TempDir tmp;
  const fs::path ks = tmp.path / "ks";
  init_keystore(ks, KeystoreOptions{});
  add_identity(ks, "old", dds::Role::operator_role, Validity{-std::chrono::hours(48), -std::chrono::hours(24)});
  const IdentityReport report = check_identity(dds::enclave_files(ks, "old"));
  CHECK_THAT(all(report), Catch::Contains("certificate") && Catch::Contains("expired on") &&
                              Catch::Contains("security add") && Catch::Contains("permissions"));
  CHECK_THROWS_WITH(load_identity(ks, "old"), Catch::Contains("cannot be used") && Catch::Contains("expired"));
}

TEST_CASE("a certificate of another keystore's CA is refused as foreign") {
  const TempDir tmp;
  init_keystore(tmp.path / "ours", KeystoreOptions{});
  init_keystore(tmp.path / "theirs", KeystoreOptions{});
  add_identity(tmp.path / "theirs", "intruder", dds::Role::operator_role);
  dds::SecurityFiles files = dds::enclave_files(tmp.path / "ours", kDaemonIdentity);
  const dds::SecurityFiles foreign = dds::enclave_files(tmp.path / "theirs", "intruder");
  files.certificate = foreign.certificate;
  files.private_key = foreign.private_key;
  files.permissions = foreign.permissions;
  const std::string problems = all(check_identity(files));
  CHECK_THAT(problems, Catch::Contains("is not signed by the identity CA") && Catch::Contains("another keystore"));
  CHECK_THAT(problems, Catch::Contains("does not verify against the permissions CA"));
}

TEST_CASE("permissions of another identity, a key of another certificate and a tampered document are each named") {
  const TempDir tmp;
  const fs::path ks = tmp.path / "ks";
  init_keystore(ks, KeystoreOptions{});
  add_identity(ks, "a", dds::Role::controller);
  add_identity(ks, "b", dds::Role::operator_role);
  dds::SecurityFiles files = dds::enclave_files(ks, "a");
  files.permissions = dds::enclave_files(ks, "b").permissions;
  CHECK_THAT(all(check_identity(files)), Catch::Contains("belong to another identity"));

  files = dds::enclave_files(ks, "a");
  files.private_key = dds::enclave_files(ks, "b").private_key;
  CHECK_THAT(all(check_identity(files)), Catch::Contains("is not the key of the certificate"));

  files = dds::enclave_files(ks, "a");
  std::string signed_text = slurp(files.permissions);
  const auto at = signed_text.find("robstride.controller.a");
  REQUIRE(at != std::string::npos);
  signed_text.replace(at, std::string("robstride.controller.a").size(), "robstride.operator.aa");
  fs::remove(files.permissions);
  std::ofstream(files.permissions) << signed_text;
  CHECK_THAT(all(check_identity(files)), Catch::Contains("does not verify"));
}

TEST_CASE("a missing file and a key open to every user are each named with the file") {
  const TempDir tmp;
  const fs::path ks = tmp.path / "ks";
  init_keystore(ks, KeystoreOptions{});
  dds::SecurityFiles files = dds::enclave_files(ks, kDaemonIdentity);
  ::chmod(files.private_key.c_str(), 0644);
  CHECK_THAT(all(check_identity(files)), Catch::Contains("open to every user") && Catch::Contains("0644"));
  files.governance = ks / "nowhere.p7s";
  CHECK_THAT(all(check_identity(files)), Catch::Contains("nowhere.p7s: cannot be read (no such file)"));
}

TEST_CASE("an identity says how many days it has left, so the daemon warns before it ends") {
  const TempDir tmp;
  const fs::path ks = tmp.path / "ks";
  init_keystore(ks, KeystoreOptions{});
  add_identity(ks, "short", dds::Role::observer, Validity{-std::chrono::hours(1), std::chrono::hours(24 * 10 + 2)});
  const Identity identity = load_identity(ks, "short");
  CHECK(identity.days_left() == 10);
  CHECK(identity.days_left() < kExpiryWarningDays);
  CHECK(load_identity(ks, kDaemonIdentity).days_left() > 3000);
}
