// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include "robstride/protocol/faults.hpp"

using namespace robstride::protocol;

TEST_CASE("fault names: every set bit by name, in bit order, for the motor's model") {
  CHECK(fault_names(0, 0, Model::rs03).empty());
  CHECK(fault_names(feedback_fault::over_temperature | feedback_fault::encoder, 0, Model::rs03) ==
        "over_temperature, encoder");
  CHECK(fault_names(feedback_fault::stall, 0, Model::rs03) == "stall");
  CHECK(fault_names(feedback_fault::stall, 0, Model::cybergear) == "hall_encoder");
  CHECK(fault_names(0, (1U << 0) | (1U << 14), Model::rs00) == "over_temperature, stall_overload");
  CHECK(fault_names(0, 1U << 14, Model::cybergear) == "overload");
  CHECK(fault_names(0, 1U << 30, Model::rs00) == "fault_bit_30");  // undocumented, still shown
}

TEST_CASE("fault names: a fault both the feedback bits and the fault word report is named once") {
  CHECK(fault_names(feedback_fault::under_voltage, 1U << 2, Model::rs00) == "under_voltage");
  CHECK(fault_names(feedback_fault::over_temperature, 1U << 0, Model::rs03) == "over_temperature");
  CHECK(fault_names(feedback_fault::over_temperature | feedback_fault::encoder, (1U << 0) | (1U << 3), Model::rs03) ==
        "over_temperature, encoder, over_voltage");
  CHECK(fault_names(0, (1U << 8) | (1U << 9) | (1U << 14), Model::cybergear) == "overload");
  CHECK(fault_names_any_model(feedback_fault::over_temperature, 1U << 0) == "over_temperature");
  CHECK(fault_names_any_model(feedback_fault::under_voltage, (1U << 2) | (1U << 9)) ==
        "under_voltage, position_init/overload");
}

TEST_CASE("fault names of a motor of unknown model name a model-dependent bit both ways") {
  CHECK(fault_names_any_model(feedback_fault::over_current, 0) == "over_current");
  CHECK(fault_names_any_model(feedback_fault::stall, 0) == "stall/hall_encoder");
  CHECK(fault_names_any_model(0, 1U << 9) == "position_init/overload");
  CHECK(fault_names_any_model(0, 1U << 4) == "phase_b_over_current");
}
