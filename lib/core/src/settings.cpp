// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/settings.hpp"

namespace robstride::core {

void stagger_buses(std::span<BusSettings> buses) noexcept {
  for (std::size_t i = 0; i < buses.size(); ++i) {
    buses[i].phase = static_cast<double>(i) / static_cast<double>(buses.size());
  }
}

}  // namespace robstride::core
