// SPDX-License-Identifier: Apache-2.0
#include "direct_link.hpp"

#include <poll.h>

#include <array>

#include "robstride/protocol/codec.hpp"
#include "robstride/protocol/mit.hpp"

namespace robstridectl {

namespace rp = robstride::protocol;
namespace mit = robstride::protocol::mit;
namespace can = robstride::can;
using Clock = std::chrono::steady_clock;

DirectLink::DirectLink(can::Port& port, rp::ModelSpec spec, std::chrono::milliseconds reply_timeout,
                       DirectProtocol protocol)
    : port_(port), spec_(spec), reply_timeout_(reply_timeout), protocol_(protocol) {
  bridge_.speed_limit = spec.ranges.velocity_max;
  bridge_.current_limit = spec.ranges.current_max;
}

bool DirectLink::send(const rp::Message& message, std::optional<rp::Protocol> protocol) {
  std::optional<rp::CanFrame> frame;
  if (protocol.value_or(protocol_.protocol) == rp::Protocol::mit) {
    const auto bridged = mit::to_mit(message, bridge_);
    if (!bridged.ok()) {
      return false;
    }
    const auto encoded = mit::encode(bridged.value(), spec_.ranges);
    if (encoded.ok()) {
      frame = encoded.value();
    }
  } else if (const auto encoded = rp::encode(message, spec_.ranges); encoded.ok()) {
    frame = encoded.value();
  }
  if (!frame) {
    return false;
  }
  ++frames_sent_;
  return port_.send(*frame) == can::SendStatus::sent;
}

std::optional<std::pair<std::uint8_t, rp::Message>> DirectLink::read_reply(const rp::CanFrame& frame) {
  if (frame.extended) {
    const auto message = rp::decode_reply(frame, spec_);
    if (!message.ok()) {
      return std::nullopt;  // requests of another host, or noise: not an answer
    }
    return std::pair{rp::motor_id_of(frame, rp::Direction::to_host), message.value()};
  }
  const std::array<std::uint8_t, 1> hosts{protocol_.host_id};
  const auto message = mit::decode_reply(frame, spec_.ranges, hosts);
  if (!message.ok()) {
    return std::nullopt;
  }
  const auto reply = mit::from_mit(message.value(), bridge_);
  if (!reply) {
    return std::nullopt;
  }
  return std::pair{mit::reply_motor_id(frame, hosts), *reply};
}

bool DirectLink::receive_until(Clock::time_point until, const Receive& visit) {
  std::array<can::ReceivedFrame, 32> frames{};
  std::array<can::BusEvent, 16> events{};
  while (true) {
    const std::size_t n = port_.receive(frames);
    port_.take_events(events);
    for (std::size_t i = 0; i < n; ++i) {
      const auto reply = read_reply(frames[i].frame);
      const rp::Protocol spoken = frames[i].frame.extended ? rp::Protocol::private_can : rp::Protocol::mit;
      if (reply && visit(reply->first, reply->second, spoken)) {
        return true;
      }
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now());
    if (left.count() < 0) {
      return false;
    }
    if (n == 0) {
      pollfd fd{port_.wait_fd(), POLLIN, 0};
      poll(&fd, 1, static_cast<int>(left.count()) + 1);
    }
  }
}

std::optional<rp::Message> DirectLink::exchange(const rp::Message& request, std::uint8_t motor_id, const Accept& accept,
                                                int attempts, std::optional<std::chrono::milliseconds> timeout,
                                                std::optional<rp::Protocol> protocol) {
  const rp::Protocol asked_in = protocol.value_or(protocol_.protocol);
  std::optional<rp::Message> answer;
  for (int attempt = 0; attempt < attempts && !answer; ++attempt) {
    if (!send(request, asked_in)) {
      continue;
    }
    receive_until(Clock::now() + timeout.value_or(reply_timeout_),
                  [&](std::uint8_t from, const rp::Message& message, rp::Protocol spoken) {
                    if (from == motor_id && spoken == asked_in && accept(message)) {
                      answer = message;
                      return true;
                    }
                    if (listener_) {
                      listener_(from, message, spoken);
                    }
                    return false;
                  });
  }
  return answer;
}

void DirectLink::listen(std::chrono::milliseconds window, const Visit& visit) {
  receive_until(Clock::now() + window, [&](std::uint8_t from, const rp::Message& message, rp::Protocol spoken) {
    visit(from, message, spoken);
    return false;
  });
}

}  // namespace robstridectl
