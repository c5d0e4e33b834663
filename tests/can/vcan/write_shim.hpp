// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>

namespace write_shim {
// The next `failures_left` writes to any CAN socket of this process fail
// with `failure_errno`.
extern std::atomic<int> failures_left;
extern std::atomic<int> failure_errno;
}  // namespace write_shim
