// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>

#include "direct_link.hpp"
#include "robstride/core/admin.hpp"
#include "robstride/core/frame_guard.hpp"
#include "robstride/core/settings.hpp"

namespace robstridectl {

struct DirectTarget {
  std::uint8_t id = 1;
  std::uint8_t host_id = 0xFD;
};

// Executes the daemon's admin plans (robstride/core/admin_plan.hpp) one exchange
// per step on a bus no daemon owns, so the same frames go out, the same checks
// apply and the same AdminResult (and so the same sentences) reach the user. The
// motor's state is unknown here, so what needs a stopped motor stops it first.
// Every step is tried 3 times (set-id once) before it counts as no reply.
class DirectOps {
 public:
  // Every frame passes the daemon's frame guard with the model's ranges as the limits.
  // `unguarded` (--disable-owned-param-guard) lets daemon-owned parameters, canTimeout included, through.
  DirectOps(DirectLink& link, DirectTarget target, bool unguarded = false);

  robstride::core::AdminResult run(const robstride::core::AdminRequest& request);

  robstride::core::AdminResult read_param(std::uint16_t index);
  robstride::core::AdminResult write_param(std::uint16_t index, double value, bool verify, bool store);
  robstride::core::AdminResult zero(bool store);
  robstride::core::AdminResult save();
  robstride::core::AdminResult enable();
  robstride::core::AdminResult stop();
  // The set-mode plan, up to 3 times: a motor that was still settling may ignore the write once.
  robstride::core::AdminResult set_mode(robstride::core::ControlMode mode);
  // Type 0 to each id × host id, then the MIT-protocol probe (as the daemon's scan); late answers
  // count. `progress` after each id.
  robstride::core::AdminResult scan(std::uint8_t first, std::uint8_t last, std::span<const std::uint8_t> host_ids,
                                    robstride::core::ScanProtocols protocols, std::chrono::milliseconds probe_timeout,
                                    const std::function<void(const robstride::core::AdminResult&)>& progress);

  // A setpoint of the motor's mode (loc_ref, spd_ref, iq_ref): not a parameter write a
  // client may make, so it skips the parameter policy, but it passes the frame guard; waits for
  // the status reply.
  bool set_reference(std::uint16_t index, double value);
  // Sends a type-1 frame and waits for its feedback.
  bool mit(float position, float velocity, float kp, float kd, float torque);
  // The motor's state from the last status reply, if one came.
  [[nodiscard]] const std::optional<robstride::protocol::Feedback>& last_feedback() const noexcept { return feedback_; }
  [[nodiscard]] const DirectTarget& target() const noexcept { return target_; }

 private:
  // Sends `frame` through the guard until `accept` takes a reply from `from`; keeps status replies.
  std::optional<robstride::protocol::Message> exchange(const robstride::protocol::Message& frame, std::uint8_t from,
                                                       const DirectLink::Accept& accept, int attempts = 3);

  DirectLink& link_;
  DirectTarget target_;
  bool unguarded_;
  robstride::core::MotorSettings motor_;  // no configuration here: the model's ranges are the limits
  robstride::core::FrameEnvelope envelope_;
  std::optional<robstride::protocol::Feedback> feedback_;
};

}  // namespace robstridectl
