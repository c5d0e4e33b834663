// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "robstride/client/views.hpp"
#include "robstride/dds/messages.hpp"

// Jogging from the dashboard (docs/web.md, "Jog"): the gateway, not the browser's timer, streams a
// page's setpoints to the daemon, and stops the moment the page stops asking for them.
namespace robstride_web {

// A page's `jog`: the setpoint to stream to one motor, and a keep-alive. Only one with `start`
// begins a stream: a keep-alive still in flight when a stop ended the stream never restarts it.
struct Jog {
  robstride::dds::msg::MotorSetpoint setpoint{};
  std::string motor;
  bool start = false;
};

// A page's `jog_stop`.
struct JogStop {
  std::string motor;
};

// A `jog` message's setpoint, or why it is no setpoint (the reason goes back to the page).
std::optional<std::string> parse_jog(const nlohmann::json& message, Jog& jog);

// The streams, by motor; a stream belongs to the session that started it. Not thread-safe: the
// gateway's jog thread and the server's calls share it under the gateway's lock. Time is given.
class JogStreams {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::chrono::milliseconds kKeepAlive{200};
  static constexpr std::size_t kMaxStreams = 8;
  // Called with a `jog` message for the page when its stream starts or stops.
  using Notify = std::function<void(const nlohmann::json& message)>;

  enum class Outcome : std::uint8_t { started, updated, taken, full, not_streaming };
  // Starts `session`'s stream of `jog` (with `start`), or updates it; either way a keep-alive.
  Outcome hold(std::uint64_t session, const Jog& jog, Clock::time_point now, Notify notify);

  // Ends streams, each with a `jog` message for its page saying why; returns how many ended.
  std::size_t stop(const std::string& motor, const std::string& why);
  std::size_t stop_session(std::uint64_t session, const std::string& why);
  std::size_t stop_all(const std::string& why);

  // Ends the streams whose page went quiet for kKeepAlive, and those of motors that were enabled
  // and no longer are (a disable, a fault, the daemon's watchdog, an e-stop from anywhere); the
  // setpoints of the others are due now.
  std::vector<robstride::dds::msg::MotorSetpoint> due(Clock::time_point now,
                                                      const std::vector<robstride::client::BusView>& buses);

  [[nodiscard]] std::size_t size() const noexcept { return streams_.size(); }

 private:
  struct Stream {
    std::uint64_t session = 0;
    Jog jog;
    Clock::time_point last_heard;
    bool enabled_seen = false;
    Notify notify;
  };
  void end(std::map<std::string, Stream>::iterator it, const std::string& why);

  std::map<std::string, Stream> streams_;  // by the motor as the page named it
};

// The `jog` message a page gets when its stream starts (active) or stops (why).
nlohmann::json jog_json(const std::string& motor, bool active, const std::string& why);

}  // namespace robstride_web
