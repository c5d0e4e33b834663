// SPDX-License-Identifier: Apache-2.0
// Everything a sim-rig scenario put on the bus and reported, one line each in time order, and the
// comparison of it with a recorded ("golden") trace: a refactoring of the control core that
// changes a frame, an event or a result shows up as the first line that differs.
#pragma once

#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "robstride/core/admin.hpp"
#include "robstride/protocol/codec.hpp"
#include "sim_rig.hpp"

namespace rig {

class FrameTrace {
 public:
  explicit FrameTrace(Rig& rig) : rig_(rig) {
    rig_.on_step = [this] { record(); };
  }
  FrameTrace(const FrameTrace&) = delete;
  FrameTrace& operator=(const FrameTrace&) = delete;
  ~FrameTrace() { rig_.on_step = nullptr; }

  // A line of the scenario's own (what it did next), so a difference can be placed.
  void mark(const std::string& what) { lines_.push_back(fmt::format("{:>9} -- {}", rig_.now / 1000, what)); }

  [[nodiscard]] const std::vector<std::string>& lines() const { return lines_; }

 private:
  void record() {
    std::array<can::ReceivedFrame, 64> got{};
    for (std::size_t n = rig_.sniffer->receive(got); n > 0; n = rig_.sniffer->receive(got)) {
      for (std::size_t k = 0; k < n; ++k) {
        const protocol::CanFrame& f = got[k].frame;
        const bool to_motor = protocol::guess_direction(f, protocol::kCommonHostIds) == protocol::Direction::to_motor;
        std::string data;
        for (std::size_t b = 0; b < f.dlc && b < f.data.size(); ++b) {
          data += fmt::format("{:02X}", f.data[b]);
        }
        lines_.push_back(
            fmt::format("{:>9} {} {:08X}#{}", got[k].monotonic_ns / 1000, to_motor ? "->" : "<-", f.id, data));
      }
    }
    for (; events_seen_ < rig_.events.size(); ++events_seen_) {
      const core::BusMotorEvent& e = rig_.events[events_seen_];
      lines_.push_back(fmt::format("{:>9} event motor {}: {}", e.event.time_ns / 1000, e.motor, describe(e.event)));
    }
    for (; results_seen_ < rig_.results.size(); ++results_seen_) {
      const core::AdminResult& r = rig_.results[results_seen_];
      lines_.push_back(
          fmt::format("{:>9} result {}", rig_.now / 1000, describe(r, "motor " + std::to_string(r.motor))));
    }
  }

  Rig& rig_;
  std::vector<std::string> lines_;
  std::size_t events_seen_ = 0;
  std::size_t results_seen_ = 0;
};

inline std::vector<std::string> read_lines(const std::filesystem::path& path) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    lines.push_back(line);
  }
  return lines;
}

inline void write_lines(const std::filesystem::path& path, const std::vector<std::string>& lines) {
  std::ofstream out(path);
  for (const auto& line : lines) {
    out << line << '\n';
  }
}

// Empty when `actual` equals the golden trace `name` in `golden_dir`; otherwise where they part.
// With ROBSTRIDE_UPDATE_GOLDEN=1 the golden trace is rewritten instead (a behaviour change on
// purpose: say in the commit which lines changed and why).
inline std::string compare_with_golden(const std::filesystem::path& golden_dir, const std::string& name,
                                       const std::vector<std::string>& actual) {
  const std::filesystem::path golden = golden_dir / (name + ".trace");
  const char* update = std::getenv("ROBSTRIDE_UPDATE_GOLDEN");  // NOLINT(concurrency-mt-unsafe): no thread runs yet
  if (update != nullptr && std::string(update) == "1") {
    write_lines(golden, actual);
    return {};
  }
  if (!std::filesystem::exists(golden)) {
    return fmt::format("no golden trace {}: record it with ROBSTRIDE_UPDATE_GOLDEN=1", golden.string());
  }
  const std::vector<std::string> expected = read_lines(golden);
  if (expected == actual) {
    return {};
  }
  std::size_t first = 0;
  while (first < expected.size() && first < actual.size() && expected[first] == actual[first]) {
    ++first;
  }
  const std::string actual_path = name + ".trace.actual";
  write_lines(actual_path, actual);
  std::ostringstream why;
  why << name << ": differs from " << golden.string() << " first at line " << first + 1 << " (" << expected.size()
      << " lines recorded, " << actual.size() << " now)\n"
      << "  recorded: " << (first < expected.size() ? expected[first] : "<end>") << "\n"
      << "  now:      " << (first < actual.size() ? actual[first] : "<end>") << "\n"
      << "the whole trace is in " << std::filesystem::absolute(actual_path).string()
      << "; a change on purpose is recorded with ROBSTRIDE_UPDATE_GOLDEN=1";
  return why.str();
}

}  // namespace rig
