// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>
#include <random>
#include <string>

#include "robstride/can/port.hpp"
#include "robstride/can/serial_framing.hpp"

namespace robstride::sim {

// Line noise on the way to the host: before a frame, with `probability`, 1 to 12 random bytes (now
// and then an "AT" among them, a frame's false start), and the frame itself in two writes.
struct LineNoise {
  double probability = 0;
  std::uint32_t seed = 1;
};

// The USB-CAN adapter's side of a pseudo-terminal: frames the simulated bus sends leave as AT
// frames, AT frames written to the tty (the path at `link`, a symlink to the pty's slave) come in
// as frames. The slave is held open here too, in raw mode, so the link stays usable while the
// program on it closes and reopens it (as robstrided does after an unplug).
class PtyAdapterPort final : public robstride::can::Port {
 public:
  // Throws std::runtime_error naming what failed (the pty, the link).
  explicit PtyAdapterPort(std::string link, LineNoise noise = {});
  ~PtyAdapterPort() override;
  PtyAdapterPort(const PtyAdapterPort&) = delete;
  PtyAdapterPort& operator=(const PtyAdapterPort&) = delete;
  PtyAdapterPort(PtyAdapterPort&&) = delete;
  PtyAdapterPort& operator=(PtyAdapterPort&&) = delete;

  robstride::can::SendStatus send(const robstride::protocol::CanFrame& frame) noexcept override;
  std::size_t receive(std::span<robstride::can::ReceivedFrame> out) noexcept override;
  std::size_t take_events(std::span<robstride::can::BusEvent> /*out*/) noexcept override { return 0; }
  bool set_filters(std::span<const robstride::can::CanFilter> /*filters*/) noexcept override { return true; }
  [[nodiscard]] int wait_fd() const noexcept override { return master_; }
  [[nodiscard]] robstride::can::BusState state() const noexcept override {
    return robstride::can::BusState::error_active;
  }
  [[nodiscard]] robstride::can::PortStats stats() const noexcept override { return stats_; }
  [[nodiscard]] std::string_view name() const noexcept override { return link_; }
  // Frames that went out with noise before them.
  [[nodiscard]] std::uint64_t noisy_frames() const noexcept { return noisy_frames_; }

 private:
  bool write_all(std::span<const std::uint8_t> bytes) const noexcept;
  void write_noise() noexcept;

  std::string link_;
  int master_ = -1;
  int slave_ = -1;
  robstride::can::AtStreamDecoder decoder_;
  robstride::can::PortStats stats_;
  LineNoise noise_;
  std::mt19937 random_;
  std::uint64_t noisy_frames_ = 0;
};

}  // namespace robstride::sim
