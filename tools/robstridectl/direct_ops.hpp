#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>

#include "direct_link.hpp"
#include "robstride/core/admin.hpp"
#include "robstride/core/frame_guard.hpp"

namespace robstridectl {

struct DirectTarget {
  std::uint8_t id = 1;
  std::uint8_t host_id = 0xFD;
};

// The admin operations of the daemon's engine, done one exchange at a time on a
// bus no daemon owns. Each returns the same AdminResult the daemon would, so the
// same sentences reach the user. Every step is tried 3 times before it counts as
// no reply.
class DirectOps {
 public:
  // Every frame that can move the motor passes the daemon's frame guard with the model's ranges as
  // the limits; `any_can_timeout` lets a canTimeout write through (--disable-owned-param-guard).
  DirectOps(DirectLink& link, DirectTarget target, bool any_can_timeout = false);

  robstride::core::AdminResult read_param(std::uint16_t index);
  robstride::core::AdminResult write_param(std::uint16_t index, double value, bool verify, bool store);
  // Stops the motor first: a running motor whose zero moves under it jumps.
  robstride::core::AdminResult zero(bool store);
  robstride::core::AdminResult save();
  robstride::core::AdminResult enable();
  robstride::core::AdminResult stop();
  robstride::core::AdminResult clear_fault();
  robstride::core::AdminResult version();
  robstride::core::AdminResult set_id(std::uint8_t new_id);
  // stop → write run_mode → read back, up to 3 times (firmware ignores the write while enabled).
  robstride::core::AdminResult set_run_mode(std::int32_t run_mode);
  // Type 0 to each id × host id; late answers count. `progress` after each id.
  robstride::core::AdminResult scan(std::uint8_t first, std::uint8_t last, std::span<const std::uint8_t> host_ids,
                                    std::chrono::milliseconds probe_timeout,
                                    const std::function<void(const robstride::core::AdminResult&)>& progress);

  // Writes a parameter without waiting for its acknowledgement: for streaming loc_ref and spd_ref.
  bool write_now(std::uint16_t index, double value);
  // Sends a type-1 frame and waits for its feedback.
  bool mit(float position, float velocity, float kp, float kd, float torque);
  // The motor's state from the last status reply, if one came.
  [[nodiscard]] const std::optional<robstride::protocol::Feedback>& last_feedback() const noexcept { return feedback_; }
  [[nodiscard]] const DirectTarget& target() const noexcept { return target_; }

 private:
  robstride::core::AdminResult begin(robstride::core::AdminOp op, std::uint16_t param = 0) const;
  bool await_feedback(const robstride::protocol::Message& request);
  bool await_save_ack();
  std::optional<double> read_value(std::uint16_t index, robstride::core::AdminResult& result);
  bool write_value(std::uint16_t index, double value, robstride::core::AdminResult& result);

  [[nodiscard]] robstride::protocol::Message guarded(const robstride::protocol::Message& frame) const noexcept;

  DirectLink& link_;
  DirectTarget target_;
  robstride::core::FrameEnvelope envelope_;
  std::optional<robstride::protocol::Feedback> feedback_;
};

}  // namespace robstridectl
