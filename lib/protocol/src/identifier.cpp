// SPDX-License-Identifier: Apache-2.0
#include "robstride/protocol/identifier.hpp"

namespace robstride::protocol {

std::optional<CommType> comm_type_from_int(std::uint8_t value) noexcept {
  switch (value) {
    case 0:
    case 1:
    case 2:
    case 3:
    case 4:
    case 6:
    case 7:
    case 17:
    case 18:
    case 21:
    case 22:
    case 23:
    case 24:
    case 25:
      return static_cast<CommType>(value);
    default:
      return std::nullopt;
  }
}

}  // namespace robstride::protocol
