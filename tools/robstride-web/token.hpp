// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <string_view>

namespace robstride_web {

// The secret that unlocks writes. It comes from a file that only its owner and group may read:
// anything else on the machine that can read it could move the motors.
class WriteToken {
 public:
  static constexpr std::size_t kMinChars = 16;

  // Throws std::runtime_error, saying what to fix, for a file others may read, that is not a
  // regular file, or whose token is shorter than kMinChars.
  static WriteToken from_file(const std::string& path);

  // Compares in constant time (for tokens of the same length): the time taken does not say how
  // much of a guess was right.
  [[nodiscard]] bool matches(std::string_view guess) const noexcept;

 private:
  explicit WriteToken(std::string secret) : secret_(std::move(secret)) {}
  std::string secret_;
};

}  // namespace robstride_web
