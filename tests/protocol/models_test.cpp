// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include "robstride/protocol/models.hpp"

using namespace robstride::protocol;

TEST_CASE("manual ranges per model") {
  CHECK(manual_ranges(Model::rs00) == Ranges{12.57F, 33.0F, 14.0F, 500.0F, 5.0F, 16.0F});
  CHECK(manual_ranges(Model::rs03) == Ranges{12.57F, 20.0F, 60.0F, 5000.0F, 100.0F, 43.0F});
  CHECK(manual_ranges(Model::rs04) == Ranges{12.57F, 15.0F, 120.0F, 5000.0F, 100.0F, 90.0F});
  CHECK(manual_ranges(Model::rs05).torque_max == 5.5F);
  CHECK(manual_ranges(Model::rs06) == Ranges{12.57F, 50.0F, 36.0F, 5000.0F, 100.0F, 57.0F});
  CHECK(manual_ranges(Model::el05).torque_max == 6.0F);
  CHECK(manual_ranges(Model::cybergear) == Ranges{12.57F, 30.0F, 12.0F, 500.0F, 5.0F, 23.0F});
}

TEST_CASE("every model has a distinct canonical name that parses back") {
  for (const Model m : kAllModels) {
    const auto parsed = model_named(model_name(m));
    REQUIRE(parsed.has_value());
    CHECK(*parsed == m);
  }
}

TEST_CASE("model names accept the usual spellings and reject others") {
  CHECK(model_named("RS03") == Model::rs03);
  CHECK(model_named("rs_06") == Model::rs06);
  CHECK(model_named("rs-05el") == Model::el05);
  CHECK(model_named("Xiaomi-CyberGear") == Model::cybergear);
  CHECK_FALSE(model_named("rs-07").has_value());
  CHECK_FALSE(model_named("").has_value());
  CHECK_FALSE(model_named("rs-0").has_value());
}
