// SPDX-License-Identifier: Apache-2.0
// The rotor on its own: hard stops end a joint's travel, and a disabled joint comes to rest.
#include <catch2/catch.hpp>

#include <cmath>

#include "robstride/sim/physics.hpp"

using robstride::sim::Physics;
using robstride::sim::PhysicsParams;

namespace {

// Steps `seconds` with no drive torque (a disabled motor).
void coast(Physics& p, double seconds) {
  const auto steps = static_cast<int>(seconds * 1e9 / static_cast<double>(Physics::kStepNs));
  for (int i = 0; i < steps; ++i) {
    p.step(0);
  }
}

}  // namespace

TEST_CASE("physics: a free rotor under a constant load spins up, a joint with hard stops rests against one") {
  PhysicsParams params;
  params.load_torque = 0.2;
  Physics free_rotor(params);
  coast(free_rotor, 2.0);
  CHECK(std::fabs(free_rotor.state().velocity) > 5.0);  // what the demo's gripper did

  params.hard_stop_min = -1.5;
  params.hard_stop_max = 1.5;
  Physics joint(params);
  coast(joint, 2.0);
  CHECK(joint.state().position == Approx(1.5));
  CHECK(joint.state().velocity == 0.0);
  coast(joint, 1.0);
  CHECK(joint.state().position == Approx(1.5));
  CHECK(joint.state().velocity == 0.0);
}

TEST_CASE("physics: a drive pulls a joint off its stop, and the other stop holds it too") {
  PhysicsParams params;
  params.hard_stop_min = -0.5;
  params.hard_stop_max = 0.5;
  Physics joint(params);
  for (int i = 0; i < 20'000; ++i) {
    joint.step(-1.0);
  }
  CHECK(joint.state().position == Approx(-0.5));
  CHECK(joint.state().velocity == 0.0);
  for (int i = 0; i < 2'000; ++i) {
    joint.step(1.0);
  }
  CHECK(joint.state().position > -0.5);
}

TEST_CASE("physics: without a load, friction brings a disabled joint to rest") {
  PhysicsParams params;
  Physics joint(params);
  for (int i = 0; i < 1'000; ++i) {
    joint.step(2.0);
  }
  REQUIRE(joint.state().velocity > 1.0);
  coast(joint, 5.0);
  CHECK(joint.state().velocity == 0.0);
}
