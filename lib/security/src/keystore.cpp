// SPDX-License-Identifier: Apache-2.0
#include "robstride/security/keystore.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cstdio>

#include <cerrno>
#include <fstream>
#include <sstream>
#include <system_error>

#include "robstride/security/smime.hpp"

namespace robstride::security {

namespace fs = std::filesystem;

namespace {

constexpr mode_t kSecretMode = 0600;
constexpr mode_t kPublicMode = 0644;

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  if (!in) {
    throw KeystoreError(fmt::format("cannot read {}: {}", path.string(), std::system_category().message(errno)));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Creates `path` with `mode`, never over an existing file.
void write_new(const fs::path& path, const std::string& text, mode_t mode) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0) {
    throw KeystoreError(fmt::format("cannot create {}: {}", path.string(), std::system_category().message(errno)));
  }
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n <= 0) {
      const int error = errno;
      ::close(fd);
      throw KeystoreError(fmt::format("cannot write {}: {}", path.string(), std::system_category().message(error)));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fchmod(fd, mode) != 0 || ::fsync(fd) != 0 || ::close(fd) != 0) {
    throw KeystoreError(fmt::format("cannot finish {}: {}", path.string(), std::system_category().message(errno)));
  }
}

void make_dir(const fs::path& path, mode_t mode) {
  if (::mkdir(path.c_str(), mode) != 0) {
    throw KeystoreError(
        fmt::format("cannot create directory {}: {}", path.string(), std::system_category().message(errno)));
  }
}

// A directory built beside `target` and moved into place whole (renameat2 without replace),
// so that an interrupted or failed build leaves nothing that looks finished.
class StagedDir {
 public:
  explicit StagedDir(fs::path target)
      : target_(std::move(target)), staging_(fs::path(target_.string() + fmt::format(".partial-{}", ::getpid()))) {
    fs::remove_all(staging_);
    make_dir(staging_, 0755);
  }
  StagedDir(const StagedDir&) = delete;
  StagedDir& operator=(const StagedDir&) = delete;
  StagedDir(StagedDir&&) = delete;
  StagedDir& operator=(StagedDir&&) = delete;
  ~StagedDir() {
    if (!committed_) {
      std::error_code ignored;
      fs::remove_all(staging_, ignored);
    }
  }
  [[nodiscard]] const fs::path& path() const { return staging_; }
  void commit() {
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_NOREPLACE) != 0) {
      throw KeystoreError(fmt::format("cannot move {} into place as {}: {}", staging_.string(), target_.string(),
                                      std::system_category().message(errno)));
    }
    committed_ = true;
  }

 private:
  fs::path target_;
  fs::path staging_;
  bool committed_ = false;
};

PemPair keystore_ca(const fs::path& dir) {
  return PemPair{read_text(dir / "public" / "ca.cert.pem"), read_text(dir / "private" / "ca.key.pem")};
}

// Writes NAME's enclave into `enclave` (an empty directory).
void write_enclave(const fs::path& enclave, const PemPair& ca, const std::string& governance_p7s,
                   const std::string& prefix, const std::string& name, dds::Role role, const Validity& validity) {
  const PemPair identity = make_identity(ca, name, std::string(dds::role_name(role)), validity);
  const auto facts = certificate_facts(identity.certificate);
  if (!facts) {
    throw KeystoreError("the new certificate of " + name + " cannot be read back");
  }
  const std::string permissions =
      permissions_xml(Grant{name, facts->subject, role, facts->not_before, facts->not_after}, prefix);
  write_new(enclave / "key.pem", identity.private_key, kSecretMode);
  write_new(enclave / "cert.pem", identity.certificate, kPublicMode);
  write_new(enclave / "identity_ca.cert.pem", ca.certificate, kPublicMode);
  write_new(enclave / "permissions_ca.cert.pem", ca.certificate, kPublicMode);
  write_new(enclave / "governance.p7s", governance_p7s, kPublicMode);
  write_new(enclave / "permissions.xml", permissions, kPublicMode);
  write_new(enclave / "permissions.p7s", sign_document(permissions, ca), kPublicMode);
}

}  // namespace

void init_keystore(const fs::path& dir, const KeystoreOptions& options) {
  std::error_code error;
  if (fs::exists(dir, error)) {
    if (!fs::is_directory(dir, error) || !fs::is_empty(dir, error)) {
      throw KeystoreError(
          fmt::format("{} already exists and is not an empty directory; the keystore is never "
                      "overwritten: choose another directory, or move this one away yourself",
                      dir.string()));
    }
    fs::remove(dir);
  }
  StagedDir staged(dir);
  const fs::path root = staged.path();
  make_dir(root / "public", 0755);
  make_dir(root / "private", 0700);
  make_dir(root / "enclaves", 0755);
  const PemPair ca = make_ca("robstride keystore CA", options.validity);
  write_new(root / "public" / "ca.cert.pem", ca.certificate, kPublicMode);
  write_new(root / "private" / "ca.key.pem", ca.private_key, kSecretMode);
  for (const char* alias : {"identity_ca", "permissions_ca"}) {
    fs::create_symlink("ca.cert.pem", root / "public" / (std::string(alias) + ".cert.pem"));
    fs::create_symlink("ca.key.pem", root / "private" / (std::string(alias) + ".key.pem"));
  }
  const std::string governance = governance_xml(options.prefix, options.protection);
  const std::string governance_p7s = sign_document(governance, ca);
  write_new(root / "enclaves" / "governance.xml", governance, kPublicMode);
  write_new(root / "enclaves" / "governance.p7s", governance_p7s, kPublicMode);
  const fs::path daemon = root / "enclaves" / kDaemonIdentity;
  make_dir(daemon, 0755);
  write_enclave(daemon, ca, governance_p7s, options.prefix, kDaemonIdentity, dds::Role::daemon, options.validity);
  staged.commit();
}

std::string keystore_prefix(const fs::path& dir) {
  const std::string governance = read_text(dir / "enclaves" / "governance.xml");
  const auto expression = element_text(governance, "topic_expression");
  if (!expression || expression->empty() || expression->back() != '*') {
    throw KeystoreError(
        fmt::format("{} names no robstride topic prefix; was the keystore made by robstridectl "
                    "security init?",
                    (dir / "enclaves" / "governance.xml").string()));
  }
  return expression->substr(0, expression->size() - 1);
}

void add_identity(const fs::path& dir, const std::string& name, dds::Role role, const Validity& validity) {
  if (!dds::valid_identity_name(name)) {
    throw KeystoreError(fmt::format("identity name '{}' must be 1 to 40 letters, digits, '_' or '-'", name));
  }
  const fs::path target = dir / "enclaves" / name;
  std::error_code error;
  if (fs::exists(target, error)) {
    throw KeystoreError(
        fmt::format("identity {} already exists ({}); it is never overwritten. To rotate its key, "
                    "add a new name and retire the old one (docs/security.md)",
                    name, target.string()));
  }
  const PemPair ca = keystore_ca(dir);
  const std::string prefix = keystore_prefix(dir);
  const std::string governance_p7s = read_text(dir / "enclaves" / "governance.p7s");
  StagedDir staged(target);
  write_enclave(staged.path(), ca, governance_p7s, prefix, name, role, validity);
  staged.commit();
}

}  // namespace robstride::security
