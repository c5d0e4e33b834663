// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <vector>

namespace robstrided {

// Offline and online changes of one bus's motors. Within a window each motor's first
// kLoggedPerWindow changes are logged as they come; the rest are held back and summed up once,
// when the window ends, with the bus thread's overruns meanwhile. A host too busy to run the bus
// makes every motor come and go hundreds of times a second: that is one line, not hundreds.
class FlapWatch {
 public:
  static constexpr std::int64_t kWindowNs = 10'000'000'000;
  static constexpr std::uint32_t kLoggedPerWindow = 4;  // two offline/online pairs

  struct Summary {
    std::size_t motor = 0;
    std::uint32_t changes = 0;    // in the window, logged or not
    std::uint32_t held_back = 0;  // of those, not logged
    std::uint64_t overruns = 0;   // the bus thread's, from the window's first change to its end
    std::int64_t window_ns = 0;
  };

  explicit FlapWatch(std::size_t motors) : motors_(motors) {}

  // `motor` went offline or came back at `now_ns`, with the bus's overrun count then: whether
  // to log it as it is.
  bool on_change(std::size_t motor, std::int64_t now_ns, std::uint64_t overruns);
  // The windows with held-back changes that have ended by `now_ns`, once each.
  std::vector<Summary> ended(std::int64_t now_ns, std::uint64_t overruns);

 private:
  struct Window {
    std::int64_t start_ns = 0;
    std::uint64_t overruns_at_start = 0;
    std::uint32_t changes = 0;
  };
  static Summary summary_of(std::size_t motor, const Window& w, std::uint64_t overruns) noexcept;

  std::vector<Window> motors_;
};

}  // namespace robstrided
