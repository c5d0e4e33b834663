// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <limits>

namespace robstride::core {

// Min / average / p50 / p99 / max of slot lateness (the period error: how
// long after its due time each frame went out), in fixed storage. The
// percentiles come from 1 µs buckets up to 5 ms, exact to 1 µs there; beyond,
// from 64 buckets per doubling (within 1.6 %) up to a day; max stays exact.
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
  static constexpr std::size_t kFineBuckets = 5'000;
  static constexpr std::int64_t kFineEndNs = kBucketNs * static_cast<std::int64_t>(kFineBuckets);
  static constexpr std::size_t kPerDoubling = 64;
  static constexpr std::size_t kDoublings = 25;  // 5 ms · 2^25: beyond a day
  static constexpr std::size_t kOverflowBucket = kFineBuckets + kPerDoubling * kDoublings;
  static constexpr std::size_t kBuckets = kOverflowBucket + 1;

  void add(std::int64_t lateness_ns) noexcept {
    const std::int64_t v = std::max<std::int64_t>(lateness_ns, 0);
    min_ns_ = std::min(min_ns_, v);
    max_ns_ = std::max(max_ns_, v);
    sum_ns_ += v;
    ++count_;
    ++buckets_[bucket_of(v)];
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
  [[nodiscard]] static std::size_t bucket_of(std::int64_t v) noexcept {
    if (v < kFineEndNs) {
      return static_cast<std::size_t>(v / kBucketNs);
    }
    const auto doubling = static_cast<std::size_t>(std::bit_width(static_cast<std::uint64_t>(v / kFineEndNs)) - 1);
    if (doubling >= kDoublings) {
      return kOverflowBucket;
    }
    const std::int64_t base = kFineEndNs << doubling;
    const auto within = static_cast<std::size_t>((v - base) / (base / static_cast<std::int64_t>(kPerDoubling)));
    return kFineBuckets + doubling * kPerDoubling + std::min(within, kPerDoubling - 1);
  }

  [[nodiscard]] static std::int64_t upper_bound_of(std::size_t bucket) noexcept {
    if (bucket < kFineBuckets) {
      return static_cast<std::int64_t>(bucket + 1) * kBucketNs;
    }
    if (bucket == kOverflowBucket) {
      return std::numeric_limits<std::int64_t>::max();  // the max says it
    }
    const std::size_t doubling = (bucket - kFineBuckets) / kPerDoubling;
    const std::size_t within = (bucket - kFineBuckets) % kPerDoubling;
    const std::int64_t base = kFineEndNs << doubling;
    return base + static_cast<std::int64_t>(within + 1) * (base / static_cast<std::int64_t>(kPerDoubling));
  }

  // The upper bound of the bucket holding the `rank`-th smallest sample (1-based), at most max.
  [[nodiscard]] std::int64_t percentile(std::uint64_t rank) const noexcept {
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < kBuckets; ++b) {
      seen += buckets_[b];
      if (seen >= rank) {
        return std::min(upper_bound_of(b), max_ns_);
      }
    }
    return max_ns_;
  }

  std::array<std::uint32_t, kBuckets> buckets_{};
  std::int64_t min_ns_ = std::numeric_limits<std::int64_t>::max();
  std::int64_t max_ns_ = 0;
  std::int64_t sum_ns_ = 0;
  std::uint64_t count_ = 0;
};

}  // namespace robstride::core
