// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "robstride/protocol/can_frame.hpp"

namespace robstride::can {

// Bits a classic CAN frame occupies on the wire, from start-of-frame to the
// end of the 3-bit intermission: the fields, the CRC-15 computed from them,
// and the stuff bits the transmitter really inserts (one after every five
// equal bits, from SOF to the end of the CRC).
unsigned frame_bits(const protocol::CanFrame& frame) noexcept;

// The worst case for planning: an extended frame with 8 data bytes and the
// most stuff bits possible (29), plus intermission.
inline constexpr unsigned kWorstCaseExtendedFrameBits = 160;
// The same for a standard (11-bit) frame, as the MIT protocol sends: 98 stuffable bits, 24 stuff bits.
inline constexpr unsigned kWorstCaseStandardFrameBits = 135;

// How long `frame` holds a bus running at `bitrate` bit/s.
std::int64_t frame_duration_ns(const protocol::CanFrame& frame, std::uint32_t bitrate) noexcept;

}  // namespace robstride::can
