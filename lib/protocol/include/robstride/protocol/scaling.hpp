// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

namespace robstride::protocol {

// The vendor's fixed-point formula (manual §4.4): clamp to [min, max], then
// u = floor((x - min) * (2^bits - 1) / (max - min)), with a 2 % step tolerance
// below each grid point so that decoding and re-encoding gives the same code.
// `x` must be finite; callers reject NaN (a NaN setpoint has no safe meaning).
std::uint16_t scale_to_uint(float x, float min, float max, unsigned bits) noexcept;

// Inverse: x = u * (max - min) / (2^bits - 1) + min.
float scale_from_uint(std::uint32_t u, float min, float max, unsigned bits) noexcept;

// One least significant bit of a `bits`-wide field spanning [min, max].
float scale_step(float min, float max, unsigned bits) noexcept;

inline constexpr unsigned kPrivateFieldBits = 16;

}  // namespace robstride::protocol
