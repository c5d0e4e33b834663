// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include "robstride/protocol/scaling.hpp"

using namespace robstride::protocol;

TEST_CASE("zero of a symmetric range encodes as 0x7FFF") {
  CHECK(scale_to_uint(0.0F, -14.0F, 14.0F, 16) == 0x7FFF);
  CHECK(scale_to_uint(0.0F, -12.57F, 12.57F, 16) == 0x7FFF);
}

TEST_CASE("the limits encode to the ends of the field and values beyond them clamp") {
  CHECK(scale_to_uint(14.0F, -14.0F, 14.0F, 16) == 0xFFFF);
  CHECK(scale_to_uint(-14.0F, -14.0F, 14.0F, 16) == 0x0000);
  CHECK(scale_to_uint(1e9F, -14.0F, 14.0F, 16) == 0xFFFF);
  CHECK(scale_to_uint(-1e9F, -14.0F, 14.0F, 16) == 0x0000);
  CHECK(scale_to_uint(5000.0F, 0.0F, 5000.0F, 16) == 0xFFFF);
  CHECK(scale_to_uint(-1.0F, 0.0F, 5000.0F, 16) == 0x0000);
  CHECK(scale_to_uint(1e9F, 0.0F, 5.0F, 12) == 0x0FFF);
}

TEST_CASE("every code decodes to a value that re-encodes to the same code") {
  for (std::uint32_t u = 0; u <= 0xFFFF; ++u) {
    REQUIRE(scale_to_uint(scale_from_uint(u, -12.57F, 12.57F, 16), -12.57F, 12.57F, 16) == u);
    REQUIRE(scale_to_uint(scale_from_uint(u, 0.0F, 5000.0F, 16), 0.0F, 5000.0F, 16) == u);
    REQUIRE(scale_to_uint(scale_from_uint(u, -120.0F, 120.0F, 16), -120.0F, 120.0F, 16) == u);
  }
}

TEST_CASE("decoding inverts encoding to within one step") {
  const float step = scale_step(-33.0F, 33.0F, 16);
  for (int i = 0; i <= 178; ++i) {
    const float x = -33.0F + 0.37F * static_cast<float>(i);
    const float back = scale_from_uint(scale_to_uint(x, -33.0F, 33.0F, 16), -33.0F, 33.0F, 16);
    CHECK(back <= x + 0.021F * step);
    CHECK(x - back <= step + 1e-5F);
  }
}

TEST_CASE("the ends of the field decode to the range limits") {
  CHECK(scale_from_uint(0xFFFF, -20.0F, 20.0F, 16) == Approx(20.0F));
  CHECK(scale_from_uint(0, -20.0F, 20.0F, 16) == Approx(-20.0F));
  CHECK(scale_from_uint(0xFFF, 0.0F, 500.0F, 12) == Approx(500.0F));
}
