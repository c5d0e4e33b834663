// SPDX-License-Identifier: Apache-2.0
#include "token.hpp"

#include <fmt/format.h>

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
        "token file {} holds {} characters, fewer than {}; make one: head -c 24 /dev/urandom | base64 > {} && chmod "
        "640 {}",
        path, secret.size(), kMinChars, path, path));
  }
  return WriteToken(std::move(secret));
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
