// SPDX-License-Identifier: Apache-2.0
#include "robstride/dds/cyclone_log.hpp"

#include <dds/dds.h>
#include <fmt/format.h>

#include <atomic>
#include <mutex>
#include <string>

#include "robstride/clock/clock.hpp"
#include "robstride/rt/rate_limiter.hpp"

namespace robstride::dds {

namespace {

std::atomic<std::uint64_t> g_dropped_samples{0};

// Cyclone 0.10's words for a sample it threw away on receipt.
bool says_sample_dropped(std::string_view line) noexcept {
  return line.find("dropping oversize") != std::string_view::npos ||
         (line.find("deserialization") != std::string_view::npos && line.find("failed") != std::string_view::npos);
}

CycloneLogLevel level_of(std::uint32_t priority) noexcept {
  if ((priority & (DDS_LC_FATAL | DDS_LC_ERROR)) != 0) {
    return CycloneLogLevel::error;
  }
  return (priority & DDS_LC_WARNING) != 0 ? CycloneLogLevel::warning : CycloneLogLevel::info;
}

}  // namespace

struct CycloneLogRoute::Impl {
  explicit Impl(Forward f) : forward(std::move(f)) {}

  void take(const dds_log_data_t* data) {
    std::string_view line(data->message, data->size);  // without the header (time, domain, thread)
    while (!line.empty() && (line.back() == '\n' || line.back() == ' ')) {
      line.remove_suffix(1);
    }
    if (says_sample_dropped(line)) {
      g_dropped_samples.fetch_add(1, std::memory_order_relaxed);
    }
    std::uint64_t held_back = 0;
    {
      const std::lock_guard lock(mutex);
      if (!limiter.allow(clock.now_ns(), held_back)) {
        return;
      }
    }
    const std::string text = held_back == 0 ? fmt::format("Cyclone DDS: {}", line)
                                            : fmt::format(
                                                  "Cyclone DDS: {} ({} more lines held back before it; "
                                                  "the dropped samples count in diagnostics)",
                                                  line, held_back);
    forward(level_of(data->priority), text);
  }

  Forward forward;
  MonotonicClock clock;
  std::mutex mutex;
  rt::RateLimiter limiter{kPerSecond, kBurst};
};

namespace {

void sink(void* user, const dds_log_data_t* data) noexcept {
  try {
    static_cast<CycloneLogRoute::Impl*>(user)->take(data);
  } catch (...) {  // NOLINT(bugprone-empty-catch): a log line that cannot be written is lost, not thrown into Cyclone
  }
}

}  // namespace

CycloneLogRoute::CycloneLogRoute(Forward forward) : impl_(std::make_unique<Impl>(std::move(forward))) {
  dds_set_log_sink(&sink, impl_.get());
}

CycloneLogRoute::~CycloneLogRoute() { dds_set_log_sink(nullptr, nullptr); }

std::uint64_t dropped_samples() noexcept { return g_dropped_samples.load(std::memory_order_relaxed); }

}  // namespace robstride::dds
