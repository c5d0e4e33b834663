// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/thread_death.hpp"

namespace robstride::core {

// Weak: a test executable that links a definition of its own replaces this one.
__attribute__((weak)) void fault_point(std::string_view /*thread*/) {}

}  // namespace robstride::core
