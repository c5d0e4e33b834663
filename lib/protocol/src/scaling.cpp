// SPDX-License-Identifier: Apache-2.0
#include "robstride/protocol/scaling.hpp"

#include <algorithm>
#include <cmath>

namespace robstride::protocol {

namespace {
double full_scale(unsigned bits) noexcept { return std::ldexp(1.0, static_cast<int>(bits)) - 1.0; }

// A decoded value is a float a few millionths of a step off its grid point;
// without this tolerance the floor would re-encode it one code lower.
constexpr double kGridTolerance = 0.02;
}  // namespace

std::uint16_t scale_to_uint(float x, float min, float max, unsigned bits) noexcept {
  const double clamped = std::clamp(static_cast<double>(x), static_cast<double>(min), static_cast<double>(max));
  const double scaled =
      std::floor((clamped - min) * full_scale(bits) / (static_cast<double>(max) - min) + kGridTolerance);
  return static_cast<std::uint16_t>(std::clamp(scaled, 0.0, full_scale(bits)));
}

float scale_from_uint(std::uint32_t u, float min, float max, unsigned bits) noexcept {
  return static_cast<float>(u * (static_cast<double>(max) - min) / full_scale(bits) + min);
}

float scale_step(float min, float max, unsigned bits) noexcept {
  return static_cast<float>((static_cast<double>(max) - min) / full_scale(bits));
}

}  // namespace robstride::protocol
