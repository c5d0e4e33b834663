// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/param_audit.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "robstride/protocol/firmware.hpp"

namespace robstride::core {

namespace index = protocol::param_index;
namespace run_mode = protocol::run_mode;

std::uint16_t ParamAudit::next_read(std::int32_t mode, std::int64_t now_ns) noexcept {
  std::array<std::uint16_t, 3> list{index::can_timeout, 0, 0};
  std::uint32_t count = 1;
  if (mode == run_mode::csp) {
    list[count++] = index::limit_spd;
    list[count++] = index::limit_torque;
  } else if (mode == run_mode::velocity) {
    list[count++] = index::limit_cur;
    list[count++] = index::limit_torque;
  }
  asked_ = doubt_ != 0 ? doubt_ : list[cursor_++ % count];
  next_ns_ = now_ns + kIntervalNs;
  return asked_;
}

bool ParamAudit::claim(std::uint16_t param) noexcept {
  if (param == 0 || param != asked_) {
    return false;
  }
  asked_ = 0;
  return true;
}

std::optional<AuditDrift> ParamAudit::judge(std::uint16_t param, double value, const AuditExpectation& expected,
                                            std::int64_t now_ns) noexcept {
  AuditDrift drift{param, value, value};
  bool drifted = false;
  switch (param) {
    case index::can_timeout:
      drift.expected = expected.can_timeout_ticks;
      drifted = value != drift.expected;
      break;
    case index::limit_spd:
    case index::limit_cur:
      drift.expected = expected.written_limit;
      drifted = expected.written_limit >= 0 &&
                std::fabs(value - drift.expected) > 1e-4 * std::max(1.0, std::fabs(drift.expected));
      break;
    case index::limit_torque:
      drift.expected = expected.torque_limit;
      drifted = value > drift.expected * (1 + 1e-5);
      break;
    default:
      break;
  }
  if (!drifted) {
    doubt_ = 0;
    return std::nullopt;
  }
  if (doubt_ != param) {
    doubt_ = param;
    next_ns_ = now_ns;
    return std::nullopt;
  }
  doubt_ = 0;
  return drift;
}

}  // namespace robstride::core
