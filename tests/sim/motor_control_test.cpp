// SPDX-License-Identifier: Apache-2.0
// Control modes and physics: the motor does what its control law predicts.
#include <catch2/catch.hpp>

#include <cmath>

#include "sim_harness.hpp"

using namespace sim_test;
using rp::Model;

namespace {

struct Trace {
  double max_abs_velocity = 0;
  double final_position = 0;
};

// Runs `ms` milliseconds in 1 ms steps, recording the peak speed.
Trace run_and_trace(Harness& h, std::uint8_t id, int ms) {
  Trace t;
  for (int i = 0; i < ms; ++i) {
    h.run(1 * kMs);
    t.max_abs_velocity = std::max(t.max_abs_velocity, std::fabs(h.bus().motor(id)->physics().velocity));
  }
  t.final_position = h.bus().motor(id)->position();
  return t;
}

}  // namespace

TEST_CASE("MIT: a PD step settles at the target, under load at target + load / kp") {
  Harness h;
  h.add(Model::rs00, 1);
  h.run(1 * kMs);
  h.send(rp::Enable{kHost, 1});
  h.send(rp::MitCommand{1, 1.0F, 0.0F, 20.0F, 1.0F, 0.0F});
  h.run(2000 * kMs);
  CHECK(h.bus().motor(1)->position() == Approx(1.0).margin(0.01));

  h.bus().motor(1)->set_load_torque(-2.0);
  h.send(rp::MitCommand{1, 1.0F, 0.0F, 20.0F, 1.0F, 0.0F});
  h.run(2000 * kMs);
  // kp·(p_set − p) = load; the step is at most the Coulomb friction / kp off.
  const double friction = h.bus().motor(1)->config().physics.coulomb_friction;
  CHECK(h.bus().motor(1)->position() == Approx(1.0 - 2.0 / 20.0).margin(friction / 20.0 + 0.002));
}

TEST_CASE("MIT: feed-forward torque alone is what the drive applies") {
  Harness h;
  h.add(Model::rs03, 1);
  h.run(1 * kMs);
  h.bus().motor(1)->set_load_torque(-3.0);  // hold the rotor: torque fades with speed
  h.send(rp::Enable{kHost, 1}, Model::rs03);
  h.send(rp::MitCommand{1, 0.0F, 0.0F, 0.0F, 0.0F, 3.0F}, Model::rs03);
  h.run(1 * kMs);
  CHECK(h.bus().motor(1)->physics().torque == Approx(3.0).margin(0.01));
}

TEST_CASE("velocity mode ramps at acc_rad to spd_ref") {
  Harness h;
  h.add(Model::rs00, 1);
  h.run(1 * kMs);
  h.write(1, "run_mode", 2);
  h.send(rp::Enable{kHost, 1});
  h.write(1, "acc_rad", 10.0);
  h.write(1, "spd_ref", 5.0);
  h.run(250 * kMs);
  CHECK(h.bus().motor(1)->physics().velocity == Approx(2.5).margin(0.3));
  h.run(1000 * kMs);
  CHECK(h.bus().motor(1)->physics().velocity == Approx(5.0).margin(0.05));
}

TEST_CASE("current mode: the torque is Kt times iq_ref, limited to the model's current") {
  Harness h;
  h.add(Model::rs00, 1);
  h.run(1 * kMs);
  const double kt = h.bus().motor(1)->config().physics.torque_constant;
  h.bus().motor(1)->set_load_torque(-4.0 * kt);  // hold the rotor: torque fades with speed
  h.write(1, "run_mode", 3);
  h.send(rp::Enable{kHost, 1});
  h.write(1, "iq_ref", 4.0);
  CHECK(h.bus().motor(1)->physics().torque == Approx(4.0 * kt).margin(0.01));
}

TEST_CASE("CSP reaches loc_ref without exceeding limit_spd") {
  Harness h;
  h.add(Model::rs00, 1);
  h.run(1 * kMs);
  h.write(1, "run_mode", 5);
  h.send(rp::Enable{kHost, 1});
  h.write(1, "limit_spd", 2.0);
  h.write(1, "loc_ref", 3.0);
  const Trace t = run_and_trace(h, 1, 3000);
  CHECK(t.final_position == Approx(3.0).margin(0.01));
  CHECK(t.max_abs_velocity <= 2.0 * 1.05);
  CHECK(t.max_abs_velocity >= 2.0 * 0.9);
}

TEST_CASE("PP follows a trapezoid capped at vel_max and vel_max = 0 stops it on the profile") {
  Harness h;
  h.add(Model::rs00, 1);
  h.run(1 * kMs);
  h.write(1, "run_mode", 1);
  h.send(rp::Enable{kHost, 1});
  h.write(1, "vel_max", 3.0);
  h.write(1, "acc_set", 6.0);
  h.write(1, "loc_ref", 4.0);
  const Trace t = run_and_trace(h, 1, 3000);
  CHECK(t.final_position == Approx(4.0).margin(0.01));
  CHECK(t.max_abs_velocity <= 3.0 * 1.05);
  CHECK(t.max_abs_velocity >= 3.0 * 0.9);

  h.write(1, "loc_ref", -4.0);
  run_and_trace(h, 1, 1000);
  const double moving_at = h.bus().motor(1)->position();
  h.write(1, "vel_max", 0.0);
  const Trace stop = run_and_trace(h, 1, 1500);
  CHECK(std::fabs(h.bus().motor(1)->physics().velocity) < 0.02);
  CHECK(stop.final_position > -4.0 + 0.5);
  CHECK(stop.final_position < moving_at);
}

TEST_CASE("the torque limit parameter caps every mode") {
  Harness h;
  h.add(Model::rs00, 1);
  h.run(1 * kMs);
  h.write(1, "limit_torque", 2.0);
  h.bus().motor(1)->set_load_torque(-2.0);
  h.send(rp::Enable{kHost, 1});
  h.send(rp::MitCommand{1, 0.0F, 0.0F, 0.0F, 0.0F, 10.0F});
  h.run(1 * kMs);
  CHECK(h.bus().motor(1)->physics().torque == Approx(2.0).margin(1e-6));
}

TEST_CASE("a motor held at constant current heats to ambient + I²·R·Rth") {
  Harness h;
  rs::MotorConfig config = rs::default_motor_config(Model::rs00, 1);
  config.physics.thermal_capacity = 2.0;  // a 4-minute time constant would make a slow test
  h.add(config);
  h.run(1 * kMs);
  h.write(1, "run_mode", 3);
  h.bus().motor(1)->set_load_torque(0);
  h.send(rp::Enable{kHost, 1});
  h.write(1, "iq_ref", 8.0);
  h.bus().motor(1)->set_load_torque(-8.0 * config.physics.torque_constant);  // holds the rotor still
  const double rise = 8.0 * 8.0 * config.physics.winding_resistance * config.physics.thermal_resistance;
  const double tau = config.physics.thermal_resistance * config.physics.thermal_capacity;
  h.run(static_cast<std::int64_t>(8 * tau * 1e9));
  CHECK(h.bus().motor(1)->physics().temperature == Approx(config.physics.ambient_temperature + rise).epsilon(0.02));
}

TEST_CASE("the same frames on the same seed give the same run, bit for bit") {
  const auto run_once = [] {
    rs::SimBusConfig config;
    config.seed = 42;
    Harness h(config);
    h.add(Model::rs03, 1);
    h.bus().set_wire_faults(rs::WireFaults{0.05, 0.05, 0.05, 0.05, 1'000'000});
    h.run(1 * kMs);
    h.send(rp::Enable{kHost, 1}, Model::rs03);
    std::vector<rp::CanFrame> seen;
    for (int i = 0; i < 200; ++i) {
      h.send(rp::MitCommand{1, static_cast<float>(i) * 0.01F, 0.0F, 30.0F, 1.0F, 0.0F}, Model::rs03);
      for (const auto& f : h.run(2 * kMs)) {
        seen.push_back(f.frame);
      }
    }
    return seen;
  };
  const auto first = run_once();
  CHECK(first.size() > 150);
  CHECK(first == run_once());
}
