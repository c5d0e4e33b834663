// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <set>

#include "robstride/protocol/parameters.hpp"

using namespace robstride::protocol;

TEST_CASE("the table lists every documented 0x70xx parameter once, in index order") {
  const std::set<std::uint16_t> expected{0x7005, 0x7006, 0x700A, 0x700B, 0x7010, 0x7011, 0x7014, 0x7016,
                                         0x7017, 0x7018, 0x7019, 0x701A, 0x701B, 0x701C, 0x701D, 0x701E,
                                         0x701F, 0x7020, 0x7021, 0x7022, 0x7024, 0x7025, 0x7026, 0x7028,
                                         0x7029, 0x702A, 0x702B, 0x702C, 0x702D, 0x702E};
  std::set<std::uint16_t> seen;
  std::uint16_t previous = 0;
  for (const ParamInfo& p : parameter_table()) {
    CHECK(p.index > previous);
    previous = p.index;
    seen.insert(p.index);
    CHECK_FALSE(p.name.empty());
    CHECK_FALSE(p.description.empty());
  }
  CHECK(seen == expected);
}

TEST_CASE("lookup by index and by name agree") {
  for (const ParamInfo& p : parameter_table()) {
    CHECK(find_parameter(p.index) == &p);
    CHECK(find_parameter(p.name) == &p);
  }
  CHECK(find_parameter(std::uint16_t{0x7023}) == nullptr);
  CHECK(find_parameter("no_such_param") == nullptr);
  CHECK(find_parameter("MECHPOS")->index == 0x7019);
  CHECK(find_parameter("cur_filter_gain")->index == 0x7014);
}

TEST_CASE("types follow the manual: one-byte enums, u16 period, u32 watchdog, floats") {
  CHECK(find_parameter("run_mode")->type == ParamType::u8);
  CHECK(find_parameter("zero_sta")->type == ParamType::u8);
  CHECK(find_parameter("EPScan_time")->type == ParamType::u16);
  CHECK(find_parameter("canTimeout")->type == ParamType::u32);
  CHECK(find_parameter("rotation")->type == ParamType::i16);
  CHECK(find_parameter("loc_kp")->type == ParamType::f32);
  CHECK(find_parameter("mechVel")->index == 0x701B);
  CHECK(find_parameter("iqf")->index == 0x701A);
  CHECK(find_parameter("mechPos")->access == ParamAccess::read_only);
}

TEST_CASE("every parameter packs and unpacks a value of its type") {
  for (const ParamInfo& p : parameter_table()) {
    const double sample = p.type == ParamType::f32 ? 1.5 : (p.type == ParamType::i16 ? -3.0 : 1.0);
    const auto packed = pack_param_value(p.type, sample);
    REQUIRE(packed.ok());
    CHECK(unpack_param_value(p.type, packed.value()) == sample);
  }
}

TEST_CASE("values are little-endian and narrow types leave the upper bytes zero") {
  CHECK(pack_param_value(ParamType::f32, 30.0).value() == ParamBytes{0x00, 0x00, 0xF0, 0x41});
  CHECK(pack_param_value(ParamType::u8, 5).value() == ParamBytes{0x05, 0, 0, 0});
  CHECK(pack_param_value(ParamType::u16, 0x1234).value() == ParamBytes{0x34, 0x12, 0, 0});
  CHECK(pack_param_value(ParamType::u32, 20000).value() == ParamBytes{0x20, 0x4E, 0, 0});
  CHECK(pack_param_value(ParamType::i16, -2).value() == ParamBytes{0xFE, 0xFF, 0, 0});
  CHECK(unpack_param_value(ParamType::u8, ParamBytes{0x05, 0xAA, 0xBB, 0xCC}) == 5);
  CHECK(unpack_param_value(ParamType::i16, ParamBytes{0xFE, 0xFF, 0, 0}) == -2);
}

TEST_CASE("packing refuses values the type cannot hold") {
  CHECK(pack_param_value(ParamType::u8, 256).error() == ParamValueError::out_of_type);
  CHECK(pack_param_value(ParamType::u8, -1).error() == ParamValueError::out_of_type);
  CHECK(pack_param_value(ParamType::u16, 1.5).error() == ParamValueError::not_integer);
  CHECK(pack_param_value(ParamType::u32, 4294967296.0).error() == ParamValueError::out_of_type);
  CHECK(pack_param_value(ParamType::i16, 40000).error() == ParamValueError::out_of_type);
  CHECK(pack_param_value(ParamType::f32, std::numeric_limits<double>::quiet_NaN()).error() ==
        ParamValueError::not_finite);
  CHECK(pack_param_value(ParamType::f32, std::numeric_limits<double>::infinity()).error() ==
        ParamValueError::not_finite);
  CHECK(pack_param_value(ParamType::f32, 1e300).error() == ParamValueError::out_of_type);
}

TEST_CASE("writes are checked against access, enumerations and the model's ranges") {
  const ModelSpec rs03 = model_spec(Model::rs03);
  const ModelSpec rs00 = model_spec(Model::rs00);
  CHECK(pack_param_write(*find_parameter("mechPos"), rs03, 1.0).error() == ParamValueError::read_only);
  CHECK(pack_param_write(*find_parameter("run_mode"), rs03, 4).error() == ParamValueError::not_allowed);
  CHECK(pack_param_write(*find_parameter("run_mode"), rs03, 5).ok());
  CHECK(pack_param_write(*find_parameter("limit_spd"), rs03, 20.0).ok());
  CHECK(pack_param_write(*find_parameter("limit_spd"), rs03, 20.5).error() == ParamValueError::out_of_range);
  CHECK(pack_param_write(*find_parameter("limit_spd"), rs00, 30.0).ok());
  CHECK(pack_param_write(*find_parameter("iq_ref"), rs03, -43.0).ok());
  CHECK(pack_param_write(*find_parameter("iq_ref"), rs03, -43.5).error() == ParamValueError::out_of_range);
  CHECK(pack_param_write(*find_parameter("limit_torque"), rs03, -1.0).error() == ParamValueError::out_of_range);
  CHECK(pack_param_write(*find_parameter("EPScan_time"), rs03, 0).error() == ParamValueError::out_of_range);
}

TEST_CASE("ranges follow a per-motor override of the model's ranges") {
  ModelSpec spec = model_spec(Model::rs03);
  spec.ranges.velocity_max = 50.0F;
  const auto range = param_range(*find_parameter("spd_ref"), spec);
  REQUIRE(range.has_value());
  CHECK(range->min == -50.0);
  CHECK(range->max == 50.0);
  CHECK_FALSE(param_range(*find_parameter("add_offset"), spec).has_value());
}

TEST_CASE("gains and accelerations have no upper bound but refuse a negative value") {
  const ModelSpec rs03 = model_spec(Model::rs03);
  for (const char* name : {"cur_kp", "cur_ki", "loc_kp", "spd_kp", "spd_ki", "acc_rad", "acc_set", "dcc_set"}) {
    INFO(name);
    CHECK(pack_param_write(*find_parameter(name), rs03, 1e6).ok());
    CHECK(pack_param_write(*find_parameter(name), rs03, 0.0).ok());
    CHECK(pack_param_write(*find_parameter(name), rs03, -0.1).error() == ParamValueError::out_of_range);
  }
  CHECK(format_range(*param_range(*find_parameter("loc_kp"), rs03), "") == "≥ 0");
  CHECK(format_range(*param_range(*find_parameter("limit_torque"), rs03), "N·m") == "0 .. 60 N·m");
}

TEST_CASE("type names parse back") {
  for (const ParamType t : {ParamType::u8, ParamType::u16, ParamType::u32, ParamType::i16, ParamType::f32}) {
    CHECK(param_type_named(param_type_name(t)) == t);
  }
  CHECK(param_type_named("float") == ParamType::f32);
  CHECK_FALSE(param_type_named("f64").has_value());
}
