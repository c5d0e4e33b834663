// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace robstridectl {

// Opens each CAN interface the way the daemon would and says whether it is
// usable, who owns it, or what is wrong and what to do. Returns 0 when every
// interface opened, 1 otherwise.
int run_bus_check(const std::vector<std::string>& interfaces, std::ostream& out, std::ostream& err);

}  // namespace robstridectl
