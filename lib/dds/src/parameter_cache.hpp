// SPDX-License-Identifier: Apache-2.0
// The parameters the daemon knows of each motor (what it configured, read, wrote or zeroed),
// published on the parameters topic whenever one changes. Publisher thread only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "robstride/core/admin.hpp"
#include "robstride/core/settings.hpp"
#include "robstride/dds/entity.hpp"
#include "robstride/dds/messages.hpp"

namespace robstride::dds {

class ParameterCache {
 public:
  explicit ParameterCache(std::vector<const core::BusSettings*> buses);

  // Learns from a final result; `asked` is the request it answers, when known (a write's value).
  void learn(std::size_t bus, const core::AdminResult& result, const core::AdminRequest* asked);
  [[nodiscard]] bool dirty() const noexcept { return dirty_; }
  // Writes one sample with every motor's known parameters; false when DDS refused it.
  bool publish(Writer<msg::Parameters>& writer);

 private:
  std::vector<const core::BusSettings*> buses_;
  std::vector<std::vector<std::map<std::uint16_t, double>>> known_;  // [bus][motor][index]
  bool dirty_ = true;
};

}  // namespace robstride::dds
