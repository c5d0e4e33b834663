// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

#include "robstride/client/views.hpp"
#include "robstride/dds/messages.hpp"

// The JSON forms of the daemon's samples, one per kind, as robstridectl's --json and
// robstride-web's API both send them (docs/robstridectl.md, docs/web.md).
namespace robstride::client {

// bus, name, id, model, mode, state, run_mode, configured, faults and warnings (names, for the
// motor's model), their raw words, position, velocity, torque, temperature, feedback_age_ms (null:
// never heard), applied_sequence, clamped_setpoints.
nlohmann::json motor_json(const MotorView& motor);
// What a motor is, without its state: bus, name, id, model, mode.
nlohmann::json motor_layout_json(const MotorView& motor);
// bus, sequence, wall_ns and motors (each motor_json).
nlohmann::json bus_json(const BusView& bus);
// time (UTC), wall_ns, bus, motor, kind, message.
nlohmann::json event_json(const EventView& event);
// Every field of one diagnostics sample, with its time in UTC and per-motor counters.
nlohmann::json diagnostics_json(const dds::msg::BusDiagnostics& diagnostics);
// 2026-12-24T06:40:00.123Z: wall-clock nanoseconds in ISO 8601, to the millisecond.
std::string utc_time(std::int64_t wall_ns);

}  // namespace robstride::client
