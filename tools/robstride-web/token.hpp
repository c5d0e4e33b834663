// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <string_view>

namespace robstride_web {

// The secret that unlocks writes. It comes from a file that only its owner and group may read:
// anything else on the machine that can read it could move the motors.
class WriteToken {
 public:
  // 32 characters of base64 are 192 random bits: beyond guessing at any rate a network allows.
  static constexpr std::size_t kMinChars = 32;
  static constexpr std::size_t kMadeBytes = 32;

  // Throws std::runtime_error, saying what to fix, for a file others may read, that is not a
  // regular file, or whose token is shorter than kMinChars.
  static WriteToken from_file(const std::string& path);
  // Writes kMadeBytes random bytes, as hex, to a new file at `path` with mode 640 (never over an
  // existing one: a token in use is replaced on purpose, with rm first). Throws, saying why.
  static void make_file(const std::string& path);

  // Compares in constant time (for tokens of the same length): the time taken does not say how
  // much of a guess was right.
  [[nodiscard]] bool matches(std::string_view guess) const noexcept;

 private:
  explicit WriteToken(std::string secret) : secret_(std::move(secret)) {}
  std::string secret_;
};

}  // namespace robstride_web
