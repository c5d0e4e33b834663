// SPDX-License-Identifier: Apache-2.0
#include "robstride/sim/motor_config.hpp"

namespace robstride::sim {

using protocol::Model;

MotorConfig default_motor_config(Model model, std::uint8_t id) {
  MotorConfig config;
  config.id = id;
  config.spec = protocol::model_spec(model);
  const protocol::Ranges& r = config.spec.ranges;
  for (std::size_t i = 0; i < config.uid.size(); ++i) {
    config.uid[i] = static_cast<std::uint8_t>(0x5AU ^ (id * 31U + static_cast<unsigned>(i) * 17U));
  }
  const auto model_digit = static_cast<std::uint8_t>(model <= Model::rs06 ? static_cast<int>(model) : 0);
  config.version = protocol::FirmwareVersion{{0, model_digit, 3, 41}};
  PhysicsParams& p = config.physics;
  p.torque_max = r.torque_max;
  p.velocity_max = r.velocity_max;
  p.torque_constant = r.torque_max / r.current_max;
  // Bigger motors: more rotor inertia, more friction.
  p.inertia = 0.0004 * r.torque_max;
  p.coulomb_friction = 0.004 * r.torque_max;
  p.viscous_damping = 0.001 * r.torque_max;
  // Full current held long enough reaches over-temperature.
  p.winding_resistance = 0.35;
  p.thermal_resistance = 160.0 / (r.current_max * r.current_max * p.winding_resistance);
  if (model == Model::cybergear) {
    config.bus_voltage = 24.0;
    config.thresholds.over_temperature = 80.0;
    config.thresholds.warning_temperature = 75.0;
    config.version = protocol::FirmwareVersion{{1, 2, 1, 5}};
    p.thermal_resistance = 80.0 / (r.current_max * r.current_max * p.winding_resistance);
  }
  return config;
}

}  // namespace robstride::sim
