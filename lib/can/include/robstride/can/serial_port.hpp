// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "robstride/can/event_ring.hpp"
#include "robstride/can/port.hpp"
#include "robstride/can/serial_framing.hpp"
#include "robstride/can/socketcan_port.hpp"
#include "robstride/protocol/result.hpp"

namespace robstride::can {

struct SerialOptions {
  std::uint32_t baud = 921600;     // the adapter's; 115200, 230400, 460800, 921600, 1000000, 2000000 are accepted
  std::vector<CanFilter> filters;  // empty: every frame (applied here: a tty has no kernel filters)
};

// The baud rates SerialPort::open accepts, and those as a list for a message.
bool serial_baud_accepted(std::uint32_t baud) noexcept;
std::string_view serial_baud_list() noexcept;

// RobStride's USB-CAN adapter on a tty (raw 8N1, no flow control, TIOCEXCL), speaking the AT
// framing (serial_framing.hpp), behind the same contract as SocketCanPort: nothing blocks or
// allocates after open(), wait_fd() is readable while frames or events are pending. A tty has no
// error frames: the state is error_active while the device answers reads and writes, down while it
// is gone. Unplugged, the port reports interface_gone, then tries to open the path again (0.1 s,
// doubling to 2 s) and reports reopened when the device is back.
class SerialPort final : public Port {
 public:
  static Result<std::unique_ptr<SerialPort>, OpenError> open(std::string_view path, const SerialOptions& options);
  ~SerialPort() override;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  SerialPort(SerialPort&&) = delete;
  SerialPort& operator=(SerialPort&&) = delete;

  SendStatus send(const protocol::CanFrame& frame) noexcept override;
  std::size_t receive(std::span<ReceivedFrame> out) noexcept override;
  std::size_t take_events(std::span<BusEvent> out) noexcept override;
  bool set_filters(std::span<const CanFilter> filters) noexcept override;
  [[nodiscard]] int wait_fd() const noexcept override { return epoll_fd_; }
  [[nodiscard]] BusState state() const noexcept override { return state_; }
  [[nodiscard]] PortStats stats() const noexcept override { return stats_; }
  [[nodiscard]] std::string_view name() const noexcept override { return name_; }
  // Bytes that started no frame (noise, cut frames): a wrong baud shows here.
  [[nodiscard]] std::uint64_t skipped_bytes() const noexcept { return decoder_.skipped_bytes(); }

 private:
  static constexpr std::size_t kMaxFilters = 256;
  static constexpr std::size_t kPending = 256;  // frames decoded but not yet taken
  // What may wait to go out: 512 bytes, about 5.5 ms of frames at 921600 baud, counted three ways: here,
  // in the tty's output queue, and on the link as its baud drains it (a pty or a driver with a deep
  // buffer takes far more than the wire carries). A frame that would wait longer is refused
  // (queue_full), so no setpoint goes out stale.
  static constexpr std::size_t kTxBytes = 512;
  static constexpr int kMaxOutputQueueBytes = 512;
  static constexpr double kMaxLinkBacklogBytes = 512;

  SerialPort(std::string path, const SerialOptions& options);
  // Opens and configures the tty without allocating: it also runs on the bus thread on a replug.
  int open_tty(int& error) noexcept;
  void attach(int fd) noexcept;
  void lose_device(std::int64_t now) noexcept;
  void try_reopen(std::int64_t now) noexcept;
  void flush_tx(std::int64_t now) noexcept;
  void read_tty(std::int64_t now) noexcept;
  void update_wake() noexcept;
  [[nodiscard]] bool accepted(const protocol::CanFrame& frame) const noexcept;
  void event(BusEventKind kind, std::uint32_t detail, std::int64_t now) noexcept;

  std::string path_;
  std::string name_;  // "serial:PATH"
  SerialOptions options_;
  std::array<CanFilter, kMaxFilters> filters_{};
  std::size_t filter_count_ = 0;
  int tty_fd_ = -1;
  int epoll_fd_ = -1;
  int wake_fd_ = -1;  // an eventfd, readable while frames or events wait
  bool wake_set_ = false;
  bool want_write_ = false;
  BusState state_ = BusState::error_active;
  PortStats stats_;
  EventRing events_;
  AtStreamDecoder decoder_;
  std::array<ReceivedFrame, kPending> pending_{};
  std::size_t pending_head_ = 0;
  std::size_t pending_count_ = 0;
  std::array<std::uint8_t, kTxBytes> tx_{};
  std::size_t tx_head_ = 0;
  std::size_t tx_count_ = 0;
  double link_backlog_bytes_ = 0;  // written and, at the baud, not yet on the wire
  std::int64_t link_backlog_ns_ = 0;
  std::int64_t next_reopen_ns_ = 0;
  std::int64_t reopen_backoff_ns_ = 0;
};

}  // namespace robstride::can
