// SPDX-License-Identifier: Apache-2.0
#include "robstride/client/warning_log.hpp"

#include <fmt/format.h>

#include <utility>

namespace robstride::client {

void WarningLog::add(std::string warning) {
  if (kept_.size() < capacity_) {
    kept_.push_back(std::move(warning));
  } else {
    ++dropped_;
  }
}

std::vector<std::string> WarningLog::take() {
  std::vector<std::string> taken = std::exchange(kept_, {});
  if (dropped_ > 0) {
    taken.push_back(fmt::format("{} more warning(s) dropped: only {} are kept between two reads", dropped_, capacity_));
    dropped_ = 0;
  }
  return taken;
}

}  // namespace robstride::client
