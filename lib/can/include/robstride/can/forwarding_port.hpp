// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>
#include <utility>

#include "robstride/can/port.hpp"

namespace robstride::can {

// A port that passes everything to another: the base of a wrapper that changes one thing (a
// stall, a refusal, a count) and forwards the rest. send_batch is not forwarded: the base's
// loops through this port's send, so a wrapper that changes send changes every frame. One that
// keeps the inner port's batching overrides send_batch too.
class ForwardingPort : public Port {
 public:
  explicit ForwardingPort(Port& inner) noexcept : inner_(inner) {}
  explicit ForwardingPort(std::unique_ptr<Port> owned) noexcept : owned_(std::move(owned)), inner_(*owned_) {}

  SendStatus send(const protocol::CanFrame& frame) noexcept override { return inner_.send(frame); }
  std::size_t receive(std::span<ReceivedFrame> out) noexcept override { return inner_.receive(out); }
  std::size_t take_events(std::span<BusEvent> out) noexcept override { return inner_.take_events(out); }
  bool set_filters(std::span<const CanFilter> filters) noexcept override { return inner_.set_filters(filters); }
  [[nodiscard]] int wait_fd() const noexcept override { return inner_.wait_fd(); }
  [[nodiscard]] BusState state() const noexcept override { return inner_.state(); }
  [[nodiscard]] PortStats stats() const noexcept override { return inner_.stats(); }
  [[nodiscard]] std::string_view name() const noexcept override { return inner_.name(); }

 protected:
  [[nodiscard]] Port& inner() noexcept { return inner_; }

 private:
  std::unique_ptr<Port> owned_;
  Port& inner_;
};

}  // namespace robstride::can
