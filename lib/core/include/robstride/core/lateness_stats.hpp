#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>

namespace robstride::core {

// Min / average / p99 / max of slot lateness (the period error: how long
// after its due time each frame went out), in fixed storage. The p99 comes
// from 10 µs buckets up to 5 ms, so it is exact to 10 µs; beyond that it
// reports the bucket's bound, and max stays exact.
struct LatenessSummary {
  std::int64_t min_ns = 0;
  std::int64_t avg_ns = 0;
  std::int64_t p99_ns = 0;
  std::int64_t max_ns = 0;
  std::uint64_t count = 0;
};

class LatenessStats {
 public:
  static constexpr std::int64_t kBucketNs = 10'000;
  static constexpr std::size_t kBuckets = 500;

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
    const std::uint64_t rank = count_ - count_ / 100;  // the sample at or above 99 % of them
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b <= kBuckets; ++b) {
      seen += buckets_[b];
      if (seen >= rank) {
        s.p99_ns = std::min(static_cast<std::int64_t>(b + 1) * kBucketNs, max_ns_);
        break;
      }
    }
    return s;
  }

  void reset() noexcept { *this = LatenessStats{}; }

 private:
  std::array<std::uint32_t, kBuckets + 1> buckets_{};
  std::int64_t min_ns_ = std::numeric_limits<std::int64_t>::max();
  std::int64_t max_ns_ = 0;
  std::int64_t sum_ns_ = 0;
  std::uint64_t count_ = 0;
};

}  // namespace robstride::core
