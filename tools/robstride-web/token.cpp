// SPDX-License-Identifier: Apache-2.0
#include "token.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <system_error>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace robstride_web {

WriteToken WriteToken::from_file(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec) {
    throw std::runtime_error(fmt::format("token file {}: {}", path, ec.message()));
  }
  if (status.type() != std::filesystem::file_type::regular) {
    throw std::runtime_error(fmt::format("token file {} is not a regular file", path));
  }
  const auto mode = static_cast<unsigned>(status.permissions()) & 0777U;
  if ((mode & 0007U) != 0) {
    throw std::runtime_error(fmt::format(
        "token file {} has mode {:03o}: others may read it, and with it move the motors; chmod 640 {} (owner: the "
        "service user, group: the operators)",
        path, mode, path));
  }
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) {
    throw std::runtime_error(fmt::format("token file {} could not be read", path));
  }
  std::string secret = text.str();
  while (!secret.empty() && (secret.back() == '\n' || secret.back() == '\r' || secret.back() == ' ')) {
    secret.pop_back();
  }
  if (secret.size() < kMinChars) {
    throw std::runtime_error(fmt::format(
        "token file {} holds {} characters, fewer than {}; make one: robstride-web --make-token {} (then chgrp it "
        "to the operators' group)",
        path, secret.size(), kMinChars, path));
  }
  return WriteToken(std::move(secret));
}

void WriteToken::make_file(const std::string& path) {
  std::array<unsigned char, kMadeBytes> bytes{};
  std::size_t filled = 0;
  while (filled < bytes.size()) {
    const ssize_t got = getrandom(bytes.data() + filled, bytes.size() - filled, 0);
    if (got < 0 && errno != EINTR) {
      throw std::runtime_error(fmt::format("--make-token {}: no random bytes from the kernel: {}", path,
                                           std::generic_category().message(errno)));
    }
    filled += got > 0 ? static_cast<std::size_t>(got) : 0;
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0640);
  if (fd < 0) {
    throw std::runtime_error(fmt::format("--make-token {}: {}{}", path, std::generic_category().message(errno),
                                         errno == EEXIST ? " (remove the old token first to replace it)" : ""));
  }
  // The mode asked for, whatever the umask: 640, no more and no less.
  const std::string text = fmt::format("{:02x}\n", fmt::join(bytes, ""));
  const bool written =
      ::fchmod(fd, 0640) == 0 && ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  const int saved = errno;
  ::close(fd);
  if (!written) {
    std::filesystem::remove(path);
    throw std::runtime_error(fmt::format("--make-token {}: {}", path, std::generic_category().message(saved)));
  }
}

bool WriteToken::matches(std::string_view guess) const noexcept {
  unsigned char difference = guess.size() == secret_.size() ? 0 : 1;
  for (std::size_t i = 0; i < secret_.size(); ++i) {
    const char g = i < guess.size() ? guess[i] : '\0';
    difference |= static_cast<unsigned char>(g ^ secret_[i]);
  }
  return difference == 0;
}

}  // namespace robstride_web
