// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string_view>

namespace robstride::dds {

enum class CycloneLogLevel : std::uint8_t { info, warning, error };

// Cyclone DDS's own log lines (its warnings and errors, which it otherwise writes to stderr one
// per event) go to `forward`, at most kBurst at once and kPerSecond on average; the lines held
// back are counted and the next one that passes says how many. Every sample Cyclone dropped
// (larger than Internal/MaxSampleSize, or failing to deserialise against the IDL's bounds) is
// counted, whether its line passed or not. Cyclone's sink is process-wide: one route at a time;
// the destructor gives Cyclone its default sink back. `forward` is called on Cyclone's threads.
class CycloneLogRoute {
 public:
  static constexpr double kPerSecond = 0.2;
  static constexpr double kBurst = 3;
  using Forward = std::function<void(CycloneLogLevel level, std::string_view line)>;

  explicit CycloneLogRoute(Forward forward);
  ~CycloneLogRoute();
  CycloneLogRoute(const CycloneLogRoute&) = delete;
  CycloneLogRoute& operator=(const CycloneLogRoute&) = delete;
  CycloneLogRoute(CycloneLogRoute&&) = delete;
  CycloneLogRoute& operator=(CycloneLogRoute&&) = delete;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// Samples Cyclone dropped in this process while a route was installed: for the diagnostics topic.
std::uint64_t dropped_samples() noexcept;

}  // namespace robstride::dds
