// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace robstride::client {

// Warnings kept for the program to read, at most `capacity` between two takes: a domain full of
// strangers cannot grow a client that never reads them.
class WarningLog {
 public:
  explicit WarningLog(std::size_t capacity) : capacity_(capacity) {}

  void add(std::string warning);
  // What was added since the last take, the kept ones in order and then, when some were dropped,
  // one line saying how many.
  std::vector<std::string> take();

 private:
  std::size_t capacity_;
  std::vector<std::string> kept_;
  std::size_t dropped_ = 0;
};

}  // namespace robstride::client
