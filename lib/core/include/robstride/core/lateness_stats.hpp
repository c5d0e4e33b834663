// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>

namespace robstride::core {

// Min / average / p50 / p99 / max of slot lateness (the period error: how
// long after its due time each frame went out), in fixed storage. The
// percentiles come from 1 µs buckets up to 5 ms, so they are exact to 1 µs;
// beyond that they report 5 ms, and max stays exact.
struct LatenessSummary {
  std::int64_t min_ns = 0;
  std::int64_t avg_ns = 0;
  std::int64_t p50_ns = 0;
  std::int64_t p99_ns = 0;
  std::int64_t max_ns = 0;
  std::uint64_t count = 0;
};

class LatenessStats {
 public:
  static constexpr std::int64_t kBucketNs = 1'000;
  static constexpr std::size_t kBuckets = 5'000;

  void add(std::int64_t lateness_ns) noexcept {
    const std::int64_t v = std::max<std::int64_t>(lateness_ns, 0);
    min_ns_ = std::min(min_ns_, v);
    max_ns_ = std::max(max_ns_, v);
    sum_ns_ += v;
    ++count_;
    ++buckets_[std::min<std::size_t>(static_cast<std::size_t>(v / kBucketNs), kBuckets)];
  }

  [[nodiscard]] LatenessSummary summary() const noexcept {
    LatenessSummary s;
    if (count_ == 0) {
      return s;
    }
    s.min_ns = min_ns_;
    s.max_ns = max_ns_;
    s.avg_ns = sum_ns_ / static_cast<std::int64_t>(count_);
    s.count = count_;
    s.p50_ns = percentile(count_ - count_ / 2);
    s.p99_ns = percentile(count_ - count_ / 100);
    return s;
  }

  void reset() noexcept { *this = LatenessStats{}; }

 private:
  // The upper bound of the bucket holding the `rank`-th smallest sample (1-based).
  [[nodiscard]] std::int64_t percentile(std::uint64_t rank) const noexcept {
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b <= kBuckets; ++b) {
      seen += buckets_[b];
      if (seen >= rank) {
        return std::min(static_cast<std::int64_t>(b + 1) * kBucketNs, max_ns_);
      }
    }
    return max_ns_;
  }

  std::array<std::uint32_t, kBuckets + 1> buckets_{};
  std::int64_t min_ns_ = std::numeric_limits<std::int64_t>::max();
  std::int64_t max_ns_ = 0;
  std::int64_t sum_ns_ = 0;
  std::uint64_t count_ = 0;
};

}  // namespace robstride::core
