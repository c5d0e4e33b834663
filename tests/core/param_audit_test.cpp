// SPDX-License-Identifier: Apache-2.0
// The parameter audit on its own: what it reads back in turn, and when a value read back is drift.
#include <catch2/catch.hpp>

#include <vector>

#include "robstride/core/param_audit.hpp"
#include "robstride/protocol/firmware.hpp"

using robstride::core::AuditExpectation;
using robstride::core::ParamAudit;
namespace index = robstride::protocol::param_index;
namespace run_mode = robstride::protocol::run_mode;

namespace {

constexpr std::int64_t kInterval = ParamAudit::kIntervalNs;

const AuditExpectation kExpected{4000, 10.0F, 30.0F};

}  // namespace

TEST_CASE("parameter audit: the guarded parameters of each firmware mode, in turn, one per interval") {
  struct Row {
    const char* mode_name;
    std::int32_t mode;
    std::vector<std::uint16_t> reads;
  };
  const Row rows[] = {
      {"MIT", run_mode::operation_control, {index::can_timeout, index::can_timeout, index::can_timeout}},
      {"CSP", run_mode::csp, {index::can_timeout, index::limit_spd, index::limit_torque, index::can_timeout}},
      {"velocity", run_mode::velocity, {index::can_timeout, index::limit_cur, index::limit_torque, index::can_timeout}},
      {"current", run_mode::current, {index::can_timeout, index::can_timeout}},
  };
  for (const Row& row : rows) {
    DYNAMIC_SECTION(row.mode_name) {
      ParamAudit audit;
      std::int64_t now = 0;
      for (const std::uint16_t expected : row.reads) {
        REQUIRE(audit.due(now));
        CHECK(audit.next_read(row.mode, now) == expected);
        CHECK_FALSE(audit.due(now + kInterval - 1));
        now += kInterval;
      }
    }
  }
}

TEST_CASE("parameter audit: which read-backs are drift") {
  struct Row {
    const char* what;
    std::uint16_t param;
    double value;
    bool drift;
  };
  const Row rows[] = {
      {"canTimeout as set", index::can_timeout, 4000, false},
      {"canTimeout 0: the motor's watchdog off", index::can_timeout, 0, true},
      {"canTimeout one tick off", index::can_timeout, 4001, true},
      {"limit_spd as written", index::limit_spd, 10.0, false},
      {"limit_spd within float rounding", index::limit_spd, 10.0005, false},
      {"limit_spd raised", index::limit_spd, 12.0, true},
      {"limit_spd lowered", index::limit_spd, 8.0, true},
      {"limit_cur raised", index::limit_cur, 20.0, true},
      {"limit_torque lower than the limit: safer, kept", index::limit_torque, 12.0, false},
      {"limit_torque above the limit", index::limit_torque, 31.0, true},
  };
  for (const Row& row : rows) {
    DYNAMIC_SECTION(row.what) {
      ParamAudit audit;
      audit.next_read(run_mode::csp, 0);  // the next read is due an interval later
      // Once wrong is doubt: the same parameter is read again at once. Twice wrong is drift.
      const auto first = audit.judge(row.param, row.value, kExpected, 1);
      CHECK_FALSE(first);
      CHECK(audit.due(1) == row.drift);
      if (row.drift) {
        CHECK(audit.next_read(run_mode::csp, 1) == row.param);
      }
      const auto second = audit.judge(row.param, row.value, kExpected, 2);
      REQUIRE(second.has_value() == row.drift);
      if (second) {
        CHECK(second->param == row.param);
        CHECK(second->value == row.value);
      }
    }
  }
}

TEST_CASE("parameter audit: a wrong read followed by a right one is no drift") {
  ParamAudit audit;
  CHECK_FALSE(audit.judge(index::can_timeout, 0, kExpected, 0));
  CHECK_FALSE(audit.judge(index::can_timeout, 4000, kExpected, 1));
  CHECK_FALSE(audit.judge(index::can_timeout, 0, kExpected, 2));  // doubt again, not drift
}

TEST_CASE("parameter audit: a limit not written yet is not judged") {
  ParamAudit audit;
  AuditExpectation none = kExpected;
  none.written_limit = -1;
  CHECK_FALSE(audit.judge(index::limit_spd, 99, none, 0));
  CHECK_FALSE(audit.judge(index::limit_spd, 99, none, 1));
}

TEST_CASE("parameter audit: only the answer to its own read is claimed, once") {
  ParamAudit audit;
  const std::uint16_t asked = audit.next_read(run_mode::operation_control, 0);
  CHECK_FALSE(audit.claim(index::limit_spd));
  CHECK(audit.claim(asked));
  CHECK_FALSE(audit.claim(asked));  // a duplicate answer
}
