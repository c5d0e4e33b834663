// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <optional>

namespace robstride::core {

// What the guarded parameters of a running motor should read back as.
struct AuditExpectation {
  double can_timeout_ticks = 0;  // exactly this
  float written_limit = -1;      // limit_spd (CSP) or limit_cur (velocity) as last written; -1: none yet
  float torque_limit = 0;        // limit_torque: at most this
};

struct AuditDrift {
  std::uint16_t param = 0;
  double value = 0;     // what it read back as
  double expected = 0;  // what the daemon set
};

// Reads back, one per interval and in turn, the parameters that keep a running motor inside its
// envelope: its canTimeout, and the firmware mode's speed or current limit and torque limit.
// Another tool, a reboot or a bug can change them behind the daemon's back.
class ParamAudit {
 public:
  static constexpr std::int64_t kIntervalNs = 400'000'000;

  // At each enable: the first read-back is due at once.
  void restart() noexcept { next_ns_ = 0; }
  [[nodiscard]] bool due(std::int64_t now_ns) const noexcept { return now_ns >= next_ns_; }
  // The parameter to read now, for a motor in firmware mode `run_mode`.
  std::uint16_t next_read(std::int32_t run_mode, std::int64_t now_ns) noexcept;
  // A read reply for `param`: true when it answers the read this audit asked (once).
  bool claim(std::uint16_t param) noexcept;
  // The claimed read's value. A value read back wrong once is asked again in the next slot (a
  // frame damaged on the wire); wrong twice in a row is drift.
  std::optional<AuditDrift> judge(std::uint16_t param, double value, const AuditExpectation& expected,
                                  std::int64_t now_ns) noexcept;

 private:
  std::int64_t next_ns_ = 0;
  std::uint32_t cursor_ = 0;
  std::uint16_t asked_ = 0;
  std::uint16_t doubt_ = 0;
};

}  // namespace robstride::core
