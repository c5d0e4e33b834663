// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <limits>

namespace robstride::sim {

struct PhysicsParams {
  double inertia = 0.005;             // rotor + load, kg·m²
  double viscous_damping = 0.02;      // N·m·s/rad
  double coulomb_friction = 0.05;     // N·m
  double torque_max = 14.0;           // N·m, the model's peak
  double velocity_max = 33.0;         // rad/s, no-load speed: drive torque fades to 0 there
  double torque_constant = 0.875;     // N·m/A
  double winding_resistance = 0.3;    // Ω
  double thermal_resistance = 2.0;    // K/W, winding to ambient
  double thermal_capacity = 60.0;     // J/K
  double ambient_temperature = 25.0;  // °C
  double load_torque = 0.0;           // N·m, a constant external load (gravity on a joint)
  // rad, mechanical: the joint's travel ends at hard stops (a free rotor has none). A stop takes the
  // rotor's speed and holds it against whatever pushes it further.
  double hard_stop_min = -std::numeric_limits<double>::infinity();
  double hard_stop_max = std::numeric_limits<double>::infinity();
};

struct PhysicsState {
  double position = 0;        // rad, multi-turn, mechanical (before zero offset)
  double velocity = 0;        // rad/s
  double torque = 0;          // N·m the motor produced in the last step
  double current = 0;         // A
  double temperature = 25.0;  // °C, winding
};

// One rotor driven by a torque demand, integrated with a fixed step.
class Physics {
 public:
  static constexpr std::int64_t kStepNs = 100'000;  // 10 kHz

  explicit Physics(const PhysicsParams& params);

  // Integrates one step with `torque_demand` (N·m, before the drive's limits).
  void step(double torque_demand) noexcept;

  [[nodiscard]] const PhysicsState& state() const noexcept { return state_; }
  [[nodiscard]] const PhysicsParams& params() const noexcept { return params_; }
  PhysicsParams& params() noexcept { return params_; }
  void set_temperature(double celsius) noexcept { state_.temperature = celsius; }
  // A power cycle: the rotor keeps its angle and speed, the drive forgets the rest.
  void reset_drive() noexcept;

 private:
  PhysicsParams params_;
  PhysicsState state_;
};

}  // namespace robstride::sim
