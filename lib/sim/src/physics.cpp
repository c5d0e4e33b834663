// SPDX-License-Identifier: Apache-2.0
#include "robstride/sim/physics.hpp"

#include <algorithm>
#include <cmath>

namespace robstride::sim {

namespace {
constexpr double kDt = static_cast<double>(Physics::kStepNs) * 1e-9;
// Below this speed Coulomb friction holds the rotor instead of reversing it.
constexpr double kStiction = 1e-3;
}  // namespace

Physics::Physics(const PhysicsParams& params) : params_(params) { state_.temperature = params.ambient_temperature; }

void Physics::step(double torque_demand) noexcept {
  const PhysicsParams& p = params_;
  // The drive cannot add torque in the direction of motion beyond no-load speed.
  double torque = std::clamp(torque_demand, -p.torque_max, p.torque_max);
  const double speed_ratio = std::fabs(state_.velocity) / p.velocity_max;
  if (torque * state_.velocity > 0 && speed_ratio < 1.0) {
    torque *= 1.0 - speed_ratio;
  } else if (torque * state_.velocity > 0) {
    torque = 0;
  }
  const double driving = torque + p.load_torque - p.viscous_damping * state_.velocity;
  double friction = 0;
  if (std::fabs(state_.velocity) > kStiction) {
    friction = -std::copysign(p.coulomb_friction, state_.velocity);
  } else if (std::fabs(driving) <= p.coulomb_friction) {
    friction = -driving;  // static friction holds
  } else {
    friction = -std::copysign(p.coulomb_friction, driving);
  }
  const double acceleration = (driving + friction) / p.inertia;
  const double new_velocity = state_.velocity + acceleration * kDt;
  const bool held = std::fabs(state_.velocity) <= kStiction && std::fabs(driving) <= p.coulomb_friction;
  // Kinetic friction stops the rotor; it does not push it back through zero. Static friction holds
  // it: no creep at a speed below stiction.
  if (held || (friction != 0 && state_.velocity != 0 && (new_velocity * state_.velocity < 0) &&
               std::fabs(driving) <= p.coulomb_friction)) {
    state_.velocity = 0;
  } else {
    state_.velocity = new_velocity;
  }
  state_.position += state_.velocity * kDt;  // semi-implicit Euler
  if (state_.position <= p.hard_stop_min) {
    state_.position = p.hard_stop_min;
    state_.velocity = std::max(state_.velocity, 0.0);
  } else if (state_.position >= p.hard_stop_max) {
    state_.position = p.hard_stop_max;
    state_.velocity = std::min(state_.velocity, 0.0);
  }
  state_.torque = torque;
  state_.current = torque / p.torque_constant;
  const double heating = state_.current * state_.current * p.winding_resistance;
  const double cooling = (state_.temperature - p.ambient_temperature) / p.thermal_resistance;
  state_.temperature += (heating - cooling) / p.thermal_capacity * kDt;
}

void Physics::reset_drive() noexcept {
  state_.torque = 0;
  state_.current = 0;
}

}  // namespace robstride::sim
