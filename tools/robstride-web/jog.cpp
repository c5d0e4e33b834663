// SPDX-License-Identifier: Apache-2.0
#include "jog.hpp"

#include <fmt/format.h>

#include <cmath>

#include "robstride/core/setpoint.hpp"
#include "robstride/dds/wire.hpp"

namespace robstride_web {

namespace core = robstride::core;
namespace dds = robstride::dds;
using nlohmann::json;

namespace {

// A number field: absent is `fallback`; anything but a finite number is bad input.
std::optional<std::string> number(const json& message, const char* key, float fallback, float& out) {
  const auto it = message.find(key);
  if (it == message.end()) {
    out = fallback;
    return std::nullopt;
  }
  if (!it->is_number() || !std::isfinite(it->get<double>()) || std::fabs(it->get<double>()) > 1e6) {
    return fmt::format("jog: '{}' must be a finite number, got {}", key, it->dump());
  }
  out = static_cast<float>(it->get<double>());
  return std::nullopt;
}

bool names(const robstride::client::MotorView& m, const std::string& motor) {
  return m.name == motor || robstride::client::where(m) == motor;
}

}  // namespace

std::optional<std::string> parse_jog(const json& message, Jog& jog) {
  const auto motor = message.find("motor");
  if (motor == message.end() || !motor->is_string() || motor->get_ref<const std::string&>().empty() ||
      motor->get_ref<const std::string&>().size() > 63) {
    return std::string("jog: 'motor' must be a motor name or BUS:ID of at most 63 characters");
  }
  jog.motor = motor->get<std::string>();
  const auto mode_field = message.find("mode");
  const auto mode = mode_field != message.end() && mode_field->is_string()
                        ? core::control_mode_named(mode_field->get_ref<const std::string&>())
                        : std::nullopt;
  if (!mode) {
    return std::string("jog: 'mode' must be one of mit, position, velocity, current, damp, hold");
  }
  auto& s = jog.setpoint;
  s.mode = dds::wire::to_wire(*mode);
  dds::set_text(s.motor, jog.motor);
  for (const auto& [key, field] :
       {std::pair{"position", &s.position}, std::pair{"velocity", &s.velocity}, std::pair{"kp", &s.kp},
        std::pair{"kd", &s.kd}, std::pair{"torque", &s.torque}, std::pair{"current", &s.current},
        std::pair{"velocity_limit", &s.velocity_limit}, std::pair{"current_limit", &s.current_limit}}) {
    if (auto bad = number(message, key, 0.0F, *field)) {
      return bad;
    }
  }
  if (const auto start = message.find("start"); start != message.end()) {
    if (!start->is_boolean()) {
      return std::string("jog: 'start' must be true or false");
    }
    jog.start = start->get<bool>();
  }
  if (s.kp < 0 || s.kd < 0 || s.velocity_limit < 0 || s.current_limit < 0) {
    return std::string("jog: kp, kd, velocity_limit and current_limit must not be negative");
  }
  return std::nullopt;
}

json jog_json(const std::string& motor, bool active, const std::string& why) {
  json j{{"type", "jog"}, {"motor", motor}, {"active", active}};
  if (!why.empty()) {
    j["reason"] = why;
  }
  return j;
}

JogStreams::Outcome JogStreams::hold(std::uint64_t session, const Jog& jog, Clock::time_point now, Notify notify) {
  const auto it = streams_.find(jog.motor);
  if (it != streams_.end()) {
    if (it->second.session != session) {
      return Outcome::taken;
    }
    it->second.jog = jog;
    it->second.last_heard = now;
    return Outcome::updated;
  }
  if (!jog.start) {
    return Outcome::not_streaming;
  }
  if (streams_.size() >= kMaxStreams) {
    return Outcome::full;
  }
  notify(jog_json(jog.motor, true, ""));
  streams_.emplace(jog.motor, Stream{session, jog, now, false, std::move(notify)});
  return Outcome::started;
}

void JogStreams::end(std::map<std::string, Stream>::iterator it, const std::string& why) {
  it->second.notify(jog_json(it->first, false, why));
  streams_.erase(it);
}

std::size_t JogStreams::stop(const std::string& motor, const std::string& why) {
  const auto it = streams_.find(motor);
  if (it == streams_.end()) {
    return 0;
  }
  end(it, why);
  return 1;
}

std::size_t JogStreams::stop_session(std::uint64_t session, const std::string& why) {
  std::size_t ended = 0;
  for (auto it = streams_.begin(); it != streams_.end();) {
    const auto next = std::next(it);
    if (it->second.session == session) {
      end(it, why);
      ++ended;
    }
    it = next;
  }
  return ended;
}

std::size_t JogStreams::stop_all(const std::string& why) {
  const std::size_t ended = streams_.size();
  while (!streams_.empty()) {
    end(streams_.begin(), why);
  }
  return ended;
}

std::vector<dds::msg::MotorSetpoint> JogStreams::due(Clock::time_point now,
                                                     const std::vector<robstride::client::BusView>& buses) {
  std::vector<dds::msg::MotorSetpoint> out;
  for (auto it = streams_.begin(); it != streams_.end();) {
    const auto next = std::next(it);
    Stream& s = it->second;
    const robstride::client::MotorView* state = nullptr;
    for (const auto& bus : buses) {
      for (const auto& m : bus.motors) {
        state = names(m, it->first) ? &m : state;
      }
    }
    const bool enabled = state != nullptr && state->lifecycle == core::Lifecycle::enabled;
    if (now - s.last_heard > kKeepAlive) {
      end(it, fmt::format("no keep-alive from the page within {} ms: stopped streaming; the daemon's "
                          "command_timeout_ms then acts",
                          kKeepAlive.count()));
    } else if (s.enabled_seen && !enabled) {
      end(it, fmt::format("{} is {} now: stopped streaming (enable it and jog again)", it->first,
                          state != nullptr ? robstride::client::lifecycle_name(state->lifecycle) : "gone"));
    } else {
      s.enabled_seen = s.enabled_seen || enabled;
      out.push_back(s.jog.setpoint);
    }
    it = next;
  }
  return out;
}

}  // namespace robstride_web
