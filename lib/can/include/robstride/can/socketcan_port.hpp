// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "robstride/can/event_ring.hpp"
#include "robstride/can/port.hpp"
#include "robstride/protocol/result.hpp"

struct mmsghdr;

namespace robstride::can {

struct SocketCanOptions {
  std::vector<CanFilter> filters;      // empty: receive every frame
  int receive_buffer_bytes = 1 << 20;  // room for bursts while the bus thread is late
  int send_buffer_bytes = 0;           // 0: kernel default; small values bound transmit latency
  std::uint32_t bitrate = 1000000;     // only for the "bring it up" hint
};

enum class OpenErrorKind : std::uint8_t {
  no_can_support,     // the kernel has no PF_CAN / CAN_RAW
  no_such_interface,  // e.g. adapter unplugged
  not_can,            // the interface exists but is not CAN
  interface_down,
  permission_denied,
  system_error,
};

struct OpenError {
  OpenErrorKind kind;
  std::string message;  // what failed, with which value, and what to do
};

class SocketCanPort final : public Port {
 public:
  static Result<std::unique_ptr<SocketCanPort>, OpenError> open(std::string_view interface,
                                                                const SocketCanOptions& options);
  ~SocketCanPort() override;
  SocketCanPort(const SocketCanPort&) = delete;
  SocketCanPort& operator=(const SocketCanPort&) = delete;
  SocketCanPort(SocketCanPort&&) = delete;
  SocketCanPort& operator=(SocketCanPort&&) = delete;

  SendStatus send(const protocol::CanFrame& frame) noexcept override;
  void send_batch(std::span<const protocol::CanFrame> frames, std::span<SendStatus> statuses) noexcept override;
  std::size_t receive(std::span<ReceivedFrame> out) noexcept override;
  std::size_t take_events(std::span<BusEvent> out) noexcept override;
  bool set_filters(std::span<const CanFilter> filters) noexcept override;
  [[nodiscard]] int wait_fd() const noexcept override { return epoll_fd_; }
  [[nodiscard]] BusState state() const noexcept override { return state_; }
  [[nodiscard]] PortStats stats() const noexcept override { return stats_; }
  [[nodiscard]] std::string_view name() const noexcept override { return name_; }

 private:
  static constexpr std::size_t kBatch = 32;
  static constexpr std::size_t kMaxFilters = 256;
  static constexpr std::size_t kControlBytes = 64;

  enum class Failure : std::uint8_t { socket, no_such_interface, not_can, interface_down, bind, filters };
  struct SocketFailure {
    Failure what;
    int error;
  };

  SocketCanPort(std::string name, const SocketCanOptions& options);
  // Opens and binds the socket without allocating: it also runs on the bus
  // thread when an adapter comes back. Messages are built by describe_failure.
  std::optional<SocketFailure> bind_socket() noexcept;
  [[nodiscard]] OpenError describe_failure(const SocketFailure& failure) const;
  void close_can_socket() noexcept;
  bool apply_filters() noexcept;
  void drain_netlink(std::int64_t now) noexcept;
  // One recvmmsg(2) of up to out.size() datagrams: returns how many it read; `taken` counts
  // the frames among them (error frames become events).
  std::size_t receive_batch(std::span<ReceivedFrame> out, std::int64_t now, std::size_t& taken) noexcept;
  void handle_link(unsigned type, int index, unsigned flags, std::string_view ifname, std::int64_t now) noexcept;
  void handle_read_error(int error, std::int64_t now) noexcept;
  void set_state(BusState state, std::int64_t now) noexcept;
  void event(BusEventKind kind, std::uint32_t detail, std::int64_t now) noexcept;

  std::string name_;
  SocketCanOptions options_;
  std::array<CanFilter, kMaxFilters> filters_{};
  std::size_t filter_count_ = 0;
  int can_fd_ = -1;
  int netlink_fd_ = -1;
  int epoll_fd_ = -1;
  int ifindex_ = 0;
  BusState state_ = BusState::error_active;
  PortStats stats_;
  EventRing events_;
  std::uint32_t last_drop_count_ = 0;
  // Preallocated for recvmmsg, so receive() allocates nothing.
  struct Buffers;
  std::unique_ptr<Buffers> buffers_;
};

}  // namespace robstride::can
