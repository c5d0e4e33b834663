// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <fmt/format.h>
#include <unistd.h>

#include <random>
#include <string>
#include <string_view>

namespace robstride::dds {

// A client id no other client shares, now or later: replies are transient-local, so a new process
// that reused an old one's pid must not take the old process's replies for its own.
inline std::string unique_client_id(std::string_view program) {
  std::random_device entropy;
  return fmt::format("{}-{}-{:08x}", program, getpid(), entropy());
}

}  // namespace robstride::dds
