// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <optional>

namespace robstride::core {

// Counts a motor's requests and answers in windows: a second device at the same id answers every
// request twice. A CAN controller's retransmission can deliver a frame twice, so some surplus passes.
class DuplicateIdWatch {
 public:
  static constexpr std::uint32_t kWindow = 64;  // requests per window
  static constexpr std::uint32_t kSlack = 16;   // surplus answers a window tolerates

  struct Surplus {
    std::uint32_t answers = 0;
    std::uint32_t requests = 0;
  };

  // A request went out; at the end of a window with too many answers, what it counted.
  std::optional<Surplus> on_request() noexcept {
    if (++requests_ < kWindow) {
      return std::nullopt;
    }
    const Surplus window{answers_, requests_};
    requests_ = 0;
    answers_ = 0;
    if (window.answers > window.requests + kSlack) {
      return window;
    }
    return std::nullopt;
  }
  void on_answer() noexcept { ++answers_; }

 private:
  std::uint32_t requests_ = 0;
  std::uint32_t answers_ = 0;
};

}  // namespace robstride::core
