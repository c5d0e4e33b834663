// SPDX-License-Identifier: Apache-2.0
#include "robstride/client/json.hpp"

#include <fmt/format.h>

#include <ctime>
#include <string_view>

#include "robstride/protocol/faults.hpp"
#include "robstride/protocol/models.hpp"

namespace robstride::client {

namespace rp = protocol;
using nlohmann::json;

namespace {

json names_of(const std::string& comma_separated) {
  json names = json::array();
  std::size_t start = 0;
  while (start < comma_separated.size()) {
    const std::size_t end = comma_separated.find(", ", start);
    names.push_back(comma_separated.substr(start, end == std::string::npos ? std::string::npos : end - start));
    start = end == std::string::npos ? comma_separated.size() : end + 2;
  }
  return names;
}

json fault_names_json(const MotorView& m) {
  const auto model = rp::model_named(m.model);
  const auto bits = static_cast<std::uint8_t>(m.fault_bits);
  return names_of(model ? rp::fault_names(bits, m.fault_word, *model) : rp::fault_names_any_model(bits, m.fault_word));
}

json warning_names_json(std::uint32_t word) {
  json names = json::array();
  rp::for_each_word_bit(
      word, true, rp::Model::rs00, [&](std::string_view name) { names.push_back(name); },
      [&](unsigned bit) { names.push_back(fmt::format("warning_bit_{}", bit)); });
  return names;
}

json motor_diagnostics_json(const dds::msg::MotorDiagnostics& m) {
  return json{{"name", m.name},
              {"replies", m.replies},
              {"missed_replies", m.missed_replies},
              {"timeouts", m.timeouts},
              {"clamped_setpoints", m.clamped_setpoints},
              {"rejected_setpoints", m.rejected_setpoints},
              {"mode_switches", m.mode_switches},
              {"feedback_age_ns", m.feedback_age_ns},
              {"position_limit_hits", m.position_limit_hits},
              {"implausible_replies", m.implausible_replies},
              {"guard_clamped", m.guard_clamped},
              {"guard_blocked", m.guard_blocked},
              {"param_drifts", m.param_drifts},
              {"duplicate_windows", m.duplicate_windows},
              {"stores", m.stores}};
}

}  // namespace

json motor_json(const MotorView& m) {
  return json{
      {"bus", m.bus},
      {"name", m.name},
      {"id", m.id},
      {"model", m.model},
      {"mode", mode_name(m.mode)},
      {"state", lifecycle_name(m.lifecycle)},
      {"run_mode", m.run_mode},
      {"configured", m.configured},
      {"faults", fault_names_json(m)},
      {"warnings", warning_names_json(m.warning_word)},
      {"fault_bits", m.fault_bits},
      {"fault_word", m.fault_word},
      {"warning_word", m.warning_word},
      {"position", m.position},
      {"velocity", m.velocity},
      {"torque", m.torque},
      {"temperature", m.temperature},
      {"feedback_age_ms", m.feedback_age_ns < 0 ? json(nullptr) : json(static_cast<double>(m.feedback_age_ns) / 1e6)},
      {"applied_sequence", m.applied_sequence},
      {"clamped_setpoints", m.clamped_setpoints},
      {"sent_position", m.sent_position ? json(*m.sent_position) : json(nullptr)},
      {"sent_velocity", m.sent_velocity ? json(*m.sent_velocity) : json(nullptr)},
      {"sent_current", m.sent_current ? json(*m.sent_current) : json(nullptr)}};
}

json motor_layout_json(const MotorView& m) {
  return json{{"bus", m.bus}, {"name", m.name}, {"id", m.id}, {"model", m.model}, {"mode", mode_name(m.mode)}};
}

json bus_json(const BusView& bus) {
  json motors = json::array();
  for (const auto& m : bus.motors) {
    motors.push_back(motor_json(m));
  }
  return json{{"bus", bus.bus}, {"sequence", bus.sequence}, {"wall_ns", bus.wall_ns}, {"motors", std::move(motors)}};
}

json event_json(const EventView& e) {
  return json{
      {"time", utc_time(e.wall_ns)}, {"wall_ns", e.wall_ns}, {"bus", e.bus}, {"motor", e.motor}, {"kind", e.kind},
      {"message", e.message}};
}

json diagnostics_json(const dds::msg::BusDiagnostics& d) {
  json motors = json::array();
  for (std::uint32_t i = 0; i < d.motors._length; ++i) {
    motors.push_back(motor_diagnostics_json(d.motors._buffer[i]));
  }
  return json{{"bus", d.bus},
              {"can_interface", d.can_interface},
              {"time", utc_time(d.wall_ns)},
              {"wall_ns", d.wall_ns},
              {"bus_state", d.bus_state},
              {"bus_load", d.bus_load},
              {"period_error_ns",
               {{"min", d.period_error_min_ns},
                {"avg", d.period_error_avg_ns},
                {"p99", d.period_error_p99_ns},
                {"max", d.period_error_max_ns}}},
              {"state_age_ns", {{"p50", d.state_age_p50_ns}, {"p99", d.state_age_p99_ns}, {"max", d.state_age_max_ns}}},
              {"overruns", d.overruns},
              {"frames_sent", d.frames_sent},
              {"frames_received", d.frames_received},
              {"frames_dropped", d.frames_dropped},
              {"send_failed", d.send_failed},
              {"error_frames", d.error_frames},
              {"decode_errors", d.decode_errors},
              {"untrusted_frames", d.untrusted_frames},
              {"foreign_frames", d.foreign_frames},
              {"dropped_samples", d.dropped_samples},
              {"motors", motors}};
}

std::string utc_time(std::int64_t wall_ns) {
  const std::time_t seconds = wall_ns / 1'000'000'000;
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z", utc.tm_year + 1900, utc.tm_mon + 1, utc.tm_mday,
                     utc.tm_hour, utc.tm_min, utc.tm_sec, (wall_ns / 1'000'000) % 1000);
}

}  // namespace robstride::client
