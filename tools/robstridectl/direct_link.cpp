// SPDX-License-Identifier: Apache-2.0
#include "direct_link.hpp"

#include <poll.h>

#include <array>

#include "robstride/protocol/codec.hpp"

namespace robstridectl {

namespace rp = robstride::protocol;
namespace can = robstride::can;
using Clock = std::chrono::steady_clock;

DirectLink::DirectLink(can::Port& port, rp::ModelSpec spec, std::chrono::milliseconds reply_timeout)
    : port_(port), spec_(spec), reply_timeout_(reply_timeout) {}

bool DirectLink::send(const rp::Message& message) {
  const auto frame = rp::encode(message, spec_.ranges);
  if (!frame.ok()) {
    return false;
  }
  ++frames_sent_;
  return port_.send(frame.value()) == can::SendStatus::sent;
}

bool DirectLink::receive_until(Clock::time_point until,
                               const std::function<bool(std::uint8_t, const rp::Message&)>& visit) {
  std::array<can::ReceivedFrame, 32> frames{};
  std::array<can::BusEvent, 16> events{};
  while (true) {
    const std::size_t n = port_.receive(frames);
    port_.take_events(events);
    for (std::size_t i = 0; i < n; ++i) {
      const auto message = rp::decode_reply(frames[i].frame, spec_);
      if (!message.ok()) {
        continue;  // requests of another host, or noise: not an answer
      }
      const std::uint8_t from = rp::motor_id_of(frames[i].frame, rp::Direction::to_host);
      if (visit(from, message.value())) {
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
                                                int attempts, std::optional<std::chrono::milliseconds> timeout) {
  std::optional<rp::Message> answer;
  for (int attempt = 0; attempt < attempts && !answer; ++attempt) {
    if (!send(request)) {
      continue;
    }
    receive_until(Clock::now() + timeout.value_or(reply_timeout_), [&](std::uint8_t from, const rp::Message& message) {
      if (from == motor_id && accept(message)) {
        answer = message;
        return true;
      }
      if (listener_) {
        listener_(from, message);
      }
      return false;
    });
  }
  return answer;
}

void DirectLink::listen(std::chrono::milliseconds window, const Visit& visit) {
  receive_until(Clock::now() + window, [&](std::uint8_t from, const rp::Message& message) {
    visit(from, message);
    return false;
  });
}

}  // namespace robstridectl
