// SPDX-License-Identifier: Apache-2.0
#include "parameter_cache.hpp"

#include <string_view>

#include "robstride/core/motor_channel.hpp"
#include "robstride/protocol/parameters.hpp"

namespace robstride::dds {

ParameterCache::ParameterCache(std::vector<const core::BusSettings*> buses) : buses_(std::move(buses)) {
  for (const core::BusSettings* bus : buses_) {
    known_.emplace_back(bus->motors.size());
  }
}

void ParameterCache::learn(std::size_t bus, const core::AdminResult& r, const core::AdminRequest* asked) {
  if (r.status != core::AdminStatus::ok || r.motor >= known_[bus].size()) {
    return;
  }
  auto& known = known_[bus][r.motor];
  switch (r.op) {
    case core::AdminOp::read_param:
      known[r.param] = r.value;
      break;
    case core::AdminOp::write_param:
      known[r.param] = asked != nullptr ? asked->value : r.value;
      break;
    case core::AdminOp::zero:
      known[protocol::param_index::zero_sta] = 1;
      break;
    case core::AdminOp::configure: {
      const core::MotorSettings& m = buses_[bus]->motors[r.motor];
      known[protocol::param_index::can_timeout] = protocol::can_timeout_ticks(m.motor_can_timeout_ms);
      known[protocol::param_index::run_mode] = core::run_mode_of(m.mode);
      for (const auto& [param_name, value] : m.params) {
        if (const protocol::ParamInfo* info = protocol::find_parameter(std::string_view(param_name))) {
          known[info->index] = value;
        }
      }
      break;
    }
    default:
      return;
  }
  dirty_ = true;
}

bool ParameterCache::publish(Writer<msg::Parameters>& writer) {
  std::vector<std::vector<msg::ParameterValue>> values;
  std::vector<msg::MotorParameters> motors;
  for (const auto& bus_known : known_) {
    for (const auto& motor_known : bus_known) {
      auto& list = values.emplace_back();
      for (const auto& [index, value] : motor_known) {
        const protocol::ParamInfo* info = protocol::find_parameter(index);
        msg::ParameterValue v{};
        v.index = index;
        set_text(v.name, info != nullptr ? info->name : std::string_view());
        v.value = value;
        list.push_back(v);
      }
    }
  }
  std::size_t k = 0;
  for (std::size_t b = 0; b < known_.size(); ++b) {
    for (std::size_t m = 0; m < known_[b].size(); ++m, ++k) {
      msg::MotorParameters mp{};
      set_text(mp.bus, buses_[b]->name);
      set_text(mp.motor, buses_[b]->motors[m].name);
      point_at(mp.values, values[k]);
      motors.push_back(mp);
    }
  }
  msg::Parameters out{};
  point_at(out.motors, motors);
  dirty_ = false;
  return writer.write(out);
}

}  // namespace robstride::dds
