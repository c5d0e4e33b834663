// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>

#include "robstride/can/port.hpp"
#include "robstride/protocol/messages.hpp"
#include "robstride/protocol/mit_bridge.hpp"
#include "robstride/protocol/models.hpp"

namespace robstridectl {

// How the motor on the other end is spoken to: the private protocol, or the MIT protocol through
// the same bridge the daemon uses (robstride/protocol/mit_bridge.hpp), with the host id its status
// replies come from.
struct DirectProtocol {
  robstride::protocol::Protocol protocol = robstride::protocol::Protocol::private_can;
  std::uint8_t host_id = 0xFD;
};

// One request, one awaited reply, straight on a CAN port: what direct mode does
// instead of the daemon's per-motor schedule. Nothing else talks to the bus
// meanwhile (the bus lock sees to that), so the first matching reply is the answer.
// Replies are private-protocol messages whichever protocol carried them; an answer must come in
// the protocol its request went in.
class DirectLink {
 public:
  using Accept = std::function<bool(const robstride::protocol::Message&)>;
  using Visit = std::function<void(std::uint8_t motor_id, const robstride::protocol::Message&,
                                   robstride::protocol::Protocol spoken)>;

  DirectLink(robstride::can::Port& port, robstride::protocol::ModelSpec spec, std::chrono::milliseconds reply_timeout,
             DirectProtocol protocol = {});

  // Sends `request` up to `attempts` times; the first reply from `motor_id` that `accept`
  // takes within `timeout` (default: the reply timeout) of a send. Other frames go to the listener.
  // `protocol` overrides the link's for this exchange (a scan probes in both).
  std::optional<robstride::protocol::Message> exchange(const robstride::protocol::Message& request,
                                                       std::uint8_t motor_id, const Accept& accept, int attempts = 3,
                                                       std::optional<std::chrono::milliseconds> timeout = {},
                                                       std::optional<robstride::protocol::Protocol> protocol = {});
  // Sends without waiting; false when the port refused the frame or the protocol has none for it.
  bool send(const robstride::protocol::Message& message, std::optional<robstride::protocol::Protocol> protocol = {});
  // Every decodable reply that arrives within `window`, to `visit`.
  void listen(std::chrono::milliseconds window, const Visit& visit);
  // Frames that arrive while exchange() waits for another (late scan answers, reports).
  void set_listener(Visit listener) { listener_ = std::move(listener); }

  [[nodiscard]] std::chrono::milliseconds reply_timeout() const noexcept { return reply_timeout_; }
  [[nodiscard]] const robstride::protocol::ModelSpec& spec() const noexcept { return spec_; }
  [[nodiscard]] robstride::protocol::Protocol protocol() const noexcept { return protocol_.protocol; }
  [[nodiscard]] std::uint64_t frames_sent() const noexcept { return frames_sent_; }

 private:
  using Receive = std::function<bool(std::uint8_t, const robstride::protocol::Message&, robstride::protocol::Protocol)>;
  // Waits up to `until` for frames; true as soon as `visit` says it has what it waits for.
  bool receive_until(std::chrono::steady_clock::time_point until, const Receive& visit);
  // The frame as a private-protocol reply, with the motor it is from, whichever protocol carried it.
  std::optional<std::pair<std::uint8_t, robstride::protocol::Message>> read_reply(
      const robstride::protocol::CanFrame& frame);

  robstride::can::Port& port_;
  robstride::protocol::ModelSpec spec_;
  std::chrono::milliseconds reply_timeout_;
  DirectProtocol protocol_;
  robstride::protocol::mit::BridgeState bridge_;
  Visit listener_;
  std::uint64_t frames_sent_ = 0;
};

}  // namespace robstridectl
