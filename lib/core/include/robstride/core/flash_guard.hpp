// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

namespace robstride::core {

// A motor's flash endures a limited number of writes, so stores (type 22, and
// the store of a zero or a parameter write) are let through at most one per
// `min_interval` and `per_hour` an hour: a budget that starts full and refills
// evenly over the hour. Fixed size, no allocation: it lives on the bus thread.
class FlashGuard {
 public:
  FlashGuard() noexcept : FlashGuard(1'000'000'000, 60) {}
  FlashGuard(std::int64_t min_interval_ns, int per_hour) noexcept;

  // 0 when a store may go now, and counts it; otherwise the ns until one may.
  std::int64_t take(std::int64_t now_ns) noexcept;
  [[nodiscard]] std::uint64_t stores() const noexcept { return stores_; }

 private:
  std::int64_t min_interval_ns_;
  double per_hour_;
  double budget_;
  std::int64_t last_refill_ns_ = 0;
  std::int64_t last_store_ns_ = 0;
  bool stored_once_ = false;
  std::uint64_t stores_ = 0;
};

}  // namespace robstride::core
