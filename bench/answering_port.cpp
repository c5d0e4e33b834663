// SPDX-License-Identifier: Apache-2.0
#include "answering_port.hpp"

#include <sys/timerfd.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <stdexcept>
#include <utility>

#include "robstride/can/frame_bits.hpp"

namespace robstride::bench {

AnsweringPort::AnsweringPort(std::vector<sim::MotorConfig> motors, const Clock& clock, std::uint32_t bitrate)
    : clock_(clock), bitrate_(bitrate), timer_fd_(timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC)) {
  if (timer_fd_ < 0) {
    throw std::runtime_error("answering port: timerfd_create failed");
  }
  for (const sim::MotorConfig& config : motors) {
    motors_.push_back(std::make_unique<sim::Motor>(config, clock_.now_ns()));
  }
}

AnsweringPort::~AnsweringPort() { ::close(timer_fd_); }

can::SendStatus AnsweringPort::send(const protocol::CanFrame& frame) noexcept {
  const std::int64_t on_motor_ns = clock_.now_ns() + can::frame_duration_ns(frame, bitrate_);
  for (auto& motor : motors_) {
    motor->advance(on_motor_ns);
    motor->receive(frame, on_motor_ns);
    for (std::int64_t ready = motor->next_output_ns(); ready != INT64_MAX; ready = motor->next_output_ns()) {
      protocol::CanFrame reply{};
      if (!motor->pop_output(ready, reply) || count_ == kPendingCapacity) {
        break;
      }
      pending_[count_++] = Pending{reply, ready + can::frame_duration_ns(reply, bitrate_)};
    }
  }
  ++stats_.frames_sent;
  arm();
  return can::SendStatus::sent;
}

std::size_t AnsweringPort::receive(std::span<can::ReceivedFrame> out) noexcept {
  std::uint64_t expirations = 0;
  if (::read(timer_fd_, &expirations, sizeof expirations) < 0 && errno != EAGAIN) {
    ++stats_.send_errors;  // never seen: a timerfd read fails only with EAGAIN
  }
  const std::int64_t now = clock_.now_ns();
  std::size_t n = 0;
  while (n < out.size()) {
    Pending* first = earliest();
    if (first == nullptr || first->readable_ns > now) {
      break;
    }
    out[n++] = can::ReceivedFrame{first->frame, 0, now};
    *first = pending_[--count_];
  }
  stats_.frames_received += n;
  arm();
  return n;
}

AnsweringPort::Pending* AnsweringPort::earliest() noexcept {
  Pending* first = nullptr;
  for (std::size_t i = 0; i < count_; ++i) {
    if (first == nullptr || pending_[i].readable_ns < first->readable_ns) {
      first = &pending_[i];
    }
  }
  return first;
}

void AnsweringPort::arm() noexcept {
  itimerspec when{};
  if (const Pending* first = earliest(); first != nullptr) {
    const std::int64_t at = std::max<std::int64_t>(first->readable_ns, 1);
    when.it_value = timespec{static_cast<time_t>(at / 1'000'000'000), static_cast<long>(at % 1'000'000'000)};
  }
  timerfd_settime(timer_fd_, TFD_TIMER_ABSTIME, &when, nullptr);
}

}  // namespace robstride::bench
