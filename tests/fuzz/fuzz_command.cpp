// SPDX-License-Identifier: Apache-2.0
// Feeds arbitrary setpoints, as a DDS client could send them, through the
// daemon's command check into an enabled simulated motor, and watches every
// frame the bus loop sends. The promise checked: whatever the bytes, no frame
// commands a position, velocity, torque, current or gain beyond the motor's
// configured limits, and a refused setpoint changes nothing.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "envelope_check.hpp"
#include "robstride/dds/command_check.hpp"
#include "robstride/protocol/parameters.hpp"
#include "sim_rig.hpp"

namespace rp = robstride::protocol;
namespace core = robstride::core;

namespace {

using fuzz::check_frame;
using fuzz::require;

// The narrow limits of a motor on a bench, well inside the rs-00's ranges.
core::MotorLimits bench_limits() {
  core::MotorLimits l;
  l.position_min = -1.0F;
  l.position_max = 1.0F;
  l.velocity = 5.0F;
  l.torque = 4.0F;
  l.current = 5.0F;
  l.kp = 100.0F;
  l.kd = 2.0F;
  return l;
}

constexpr std::size_t kRecordSize = 1 + 9 * sizeof(float);
constexpr std::size_t kMaxRecords = 32;

robstride::dds::msg::MotorSetpoint setpoint_from(const std::uint8_t* bytes) {
  robstride::dds::msg::MotorSetpoint wire{};
  wire.mode = static_cast<std::uint8_t>(bytes[0] % 8);  // a few invalid modes too
  float* fields[] = {
      &wire.position,       &wire.velocity,      &wire.kp,          &wire.kd, &wire.torque, &wire.current,
      &wire.velocity_limit, &wire.current_limit, &wire.acceleration};
  for (std::size_t k = 0; k < 9; ++k) {
    std::memcpy(fields[k], bytes + 1 + k * sizeof(float), sizeof(float));
  }
  return wire;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::size_t records = std::min(size / kRecordSize, kMaxRecords);
  if (records == 0) {
    return 0;
  }
  auto motor = rig::motor("hip", 1, rp::Model::rs00);
  motor.limits = bench_limits();
  rig::Rig rig({motor});
  require(rig.ready());
  require(rig.simple(core::AdminOp::enable, 0)->status == core::AdminStatus::ok);
  static_cast<void>(rig.sniffed_requests());
  const rp::Ranges ranges = motor.spec.ranges;
  for (std::size_t i = 0; i < records; ++i) {
    const auto wire = setpoint_from(data + i * kRecordSize);
    const auto checked = robstride::dds::check_setpoint(wire, i + 1);
    const std::uint64_t applied_before = rig.status(0).applied_sequence;
    if (checked.ok()) {
      rig.setpoint(0, checked.value());
    }
    rig.run(2 * rig::kMs);
    if (!checked.ok()) {
      require(rig.status(0).applied_sequence == applied_before);
    }
    for (const auto& frame : rig.sniffed_requests()) {
      check_frame(frame, motor.limits, ranges);
    }
  }
  return 0;
}
