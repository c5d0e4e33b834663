// SPDX-License-Identifier: Apache-2.0
#include "robstride/can/socketcan_port.hpp"

#include <fmt/format.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <net/if.h>
#include <net/if_arp.h>
#include <sys/epoll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>

#include "errno_text.hpp"
#include "robstride/can/error_frame.hpp"
#include "robstride/can/interfaces.hpp"
#include "robstride/clock/clock.hpp"

namespace robstride::can {

namespace {

std::int64_t monotonic_now() noexcept { return MonotonicClock{}.now_ns(); }

std::string bring_up_hint(std::string_view name, std::uint32_t bitrate) {
  if (is_virtual_can(name)) {
    return fmt::format("sudo ip link set {} up", name);
  }
  return fmt::format("sudo ip link set {} up type can bitrate {}", name, bitrate);
}

OpenError socket_error(int error, std::string_view name) {
  if (error == EAFNOSUPPORT) {
    return {OpenErrorKind::no_can_support,
            fmt::format("cannot open CAN interface '{}': this kernel has no CAN support (socket(PF_CAN) failed with "
                        "EAFNOSUPPORT); load it with 'sudo modprobe can_raw' or use a kernel built with CONFIG_CAN",
                        name)};
  }
  if (error == EPROTONOSUPPORT) {
    return {OpenErrorKind::no_can_support,
            fmt::format("cannot open CAN interface '{}': the kernel has CAN but not raw CAN sockets "
                        "(EPROTONOSUPPORT); load them with 'sudo modprobe can_raw'",
                        name)};
  }
  if (error == EPERM || error == EACCES) {
    return {OpenErrorKind::permission_denied,
            fmt::format("cannot open CAN interface '{}': permission denied ({}); run as a user allowed to open "
                        "AF_CAN sockets (the robstrided service user, or root)",
                        name, errno_text(error))};
  }
  return {OpenErrorKind::system_error,
          fmt::format("cannot open CAN interface '{}': socket(PF_CAN) failed: {}", name, errno_text(error))};
}

can_frame to_kernel(const protocol::CanFrame& frame) noexcept {
  can_frame out{};
  out.can_id = frame.id & (frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  if (frame.extended) {
    out.can_id |= CAN_EFF_FLAG;
  }
  if (frame.remote) {
    out.can_id |= CAN_RTR_FLAG;
  }
  out.len = frame.dlc;
  std::memcpy(out.data, frame.data.data(), frame.data.size());
  return out;
}

protocol::CanFrame from_kernel(const can_frame& in) noexcept {
  protocol::CanFrame out;
  out.extended = (in.can_id & CAN_EFF_FLAG) != 0U;
  out.remote = (in.can_id & CAN_RTR_FLAG) != 0U;
  out.id = in.can_id & (out.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  out.dlc = in.len > 8 ? 8 : in.len;
  std::memcpy(out.data.data(), in.data, out.data.size());
  return out;
}

struct ControlData {
  std::int64_t kernel_ns = 0;
  bool has_drop_count = false;
  std::uint32_t drop_count = 0;
};

struct LinkChange {
  unsigned type = 0;
  int index = 0;
  unsigned flags = 0;
  std::array<char, IFNAMSIZ> name{};
};

// The kernel's cmsg and netlink macros are C, with casts inside; they stay in
// these two functions.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wcast-align"
#pragma GCC diagnostic ignored "-Wconversion"

ControlData parse_control(msghdr& header) noexcept {
  ControlData out;
  for (cmsghdr* c = CMSG_FIRSTHDR(&header); c != nullptr; c = CMSG_NXTHDR(&header, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
      out.kernel_ns = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
    } else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
      std::memcpy(&out.drop_count, CMSG_DATA(c), sizeof(out.drop_count));
      out.has_drop_count = true;
    }
  }
  return out;
}

// Fills `out` with the link messages in `buffer`; returns how many.
std::size_t parse_link_changes(const char* buffer, std::size_t length, std::span<LinkChange> out) noexcept {
  std::size_t n = 0;
  auto remaining = static_cast<unsigned>(length);
  for (const auto* msg = reinterpret_cast<const nlmsghdr*>(buffer); NLMSG_OK(msg, remaining) && n < out.size();
       msg = NLMSG_NEXT(msg, remaining)) {
    if (msg->nlmsg_type != RTM_NEWLINK && msg->nlmsg_type != RTM_DELLINK) {
      continue;
    }
    const auto* info = reinterpret_cast<const ifinfomsg*>(NLMSG_DATA(msg));
    LinkChange& change = out[n++];
    change = LinkChange{msg->nlmsg_type, info->ifi_index, info->ifi_flags, {}};
    auto attr_len = static_cast<unsigned>(IFLA_PAYLOAD(msg));
    for (const auto* attr = IFLA_RTA(info); RTA_OK(attr, attr_len); attr = RTA_NEXT(attr, attr_len)) {
      if (attr->rta_type == IFLA_IFNAME) {
        std::strncpy(change.name.data(), static_cast<const char*>(RTA_DATA(attr)), change.name.size() - 1);
      }
    }
  }
  return n;
}

#pragma GCC diagnostic pop

}  // namespace

struct SocketCanPort::Buffers {
  std::array<can_frame, kBatch> frames{};
  std::array<iovec, kBatch> iov{};
  std::array<mmsghdr, kBatch> headers{};
  std::array<std::array<char, kControlBytes>, kBatch> control{};
  std::array<can_frame, kBatch> tx_frames{};
  std::array<iovec, kBatch> tx_iov{};
  std::array<mmsghdr, kBatch> tx_headers{};
  std::array<char, 8192> netlink{};
};

SocketCanPort::SocketCanPort(std::string name, const SocketCanOptions& options)
    : name_(std::move(name)), options_(options), buffers_(std::make_unique<Buffers>()) {
  filter_count_ = std::min(options.filters.size(), kMaxFilters);
  std::copy_n(options.filters.begin(), filter_count_, filters_.begin());
}

SocketCanPort::~SocketCanPort() {
  close_can_socket();
  if (netlink_fd_ >= 0) {
    ::close(netlink_fd_);
  }
  if (epoll_fd_ >= 0) {
    ::close(epoll_fd_);
  }
}

Result<std::unique_ptr<SocketCanPort>, OpenError> SocketCanPort::open(std::string_view interface,
                                                                      const SocketCanOptions& options) {
  if (options.filters.size() > kMaxFilters) {
    return OpenError{OpenErrorKind::system_error, fmt::format("{} receive filters for '{}'; at most {} are supported",
                                                              options.filters.size(), interface, kMaxFilters)};
  }
  std::unique_ptr<SocketCanPort> port(new SocketCanPort(std::string(interface), options));
  if (const auto failure = port->bind_socket()) {
    return port->describe_failure(*failure);
  }
  port->epoll_fd_ = epoll_create1(EPOLL_CLOEXEC);
  port->netlink_fd_ = socket(AF_NETLINK, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, NETLINK_ROUTE);
  if (port->epoll_fd_ < 0 || port->netlink_fd_ < 0) {
    return OpenError{OpenErrorKind::system_error,
                     fmt::format("cannot watch CAN interface '{}' for link changes: {}", interface, errno_text(errno))};
  }
  sockaddr_nl local{};
  local.nl_family = AF_NETLINK;
  local.nl_groups = RTMGRP_LINK;
  if (bind(port->netlink_fd_, reinterpret_cast<sockaddr*>(&local), sizeof(local)) != 0) {
    return OpenError{OpenErrorKind::system_error,
                     fmt::format("cannot subscribe to link changes of '{}': {}", interface, errno_text(errno))};
  }
  epoll_event watch{};
  watch.events = EPOLLIN;
  watch.data.fd = port->netlink_fd_;
  epoll_ctl(port->epoll_fd_, EPOLL_CTL_ADD, port->netlink_fd_, &watch);
  watch.data.fd = port->can_fd_;
  epoll_ctl(port->epoll_fd_, EPOLL_CTL_ADD, port->can_fd_, &watch);
  return port;
}

std::optional<SocketCanPort::SocketFailure> SocketCanPort::bind_socket() noexcept {
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    return SocketFailure{Failure::socket, errno};
  }
  const auto fail = [fd](Failure what, int error) {
    ::close(fd);
    return std::optional<SocketFailure>(SocketFailure{what, error});
  };
  const unsigned index = if_nametoindex(name_.c_str());
  if (index == 0) {
    return fail(Failure::no_such_interface, errno);
  }
  ifreq request{};
  std::strncpy(request.ifr_name, name_.c_str(), IFNAMSIZ - 1);
  if (ioctl(fd, SIOCGIFHWADDR, &request) == 0 && request.ifr_hwaddr.sa_family != ARPHRD_CAN) {
    return fail(Failure::not_can, 0);
  }
  if (ioctl(fd, SIOCGIFFLAGS, &request) == 0 && (request.ifr_flags & IFF_UP) == 0) {
    return fail(Failure::interface_down, 0);
  }
  const can_err_mask_t error_mask = CAN_ERR_MASK;
  const int on = 1;
  setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &error_mask, sizeof(error_mask));
  setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on));
  setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on));
  if (options_.receive_buffer_bytes > 0) {
    // FORCE exceeds rmem_max when privileged; the plain call is the fallback.
    if (setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &options_.receive_buffer_bytes, sizeof(int)) != 0) {
      setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &options_.receive_buffer_bytes, sizeof(int));
    }
  }
  if (options_.send_buffer_bytes > 0) {
    setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &options_.send_buffer_bytes, sizeof(int));
  }
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(index);
  if (bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) != 0) {
    return fail(Failure::bind, errno);
  }
  can_fd_ = fd;
  ifindex_ = static_cast<int>(index);
  if (!apply_filters()) {
    const int error = errno;
    close_can_socket();
    return SocketFailure{Failure::filters, error};
  }
  return std::nullopt;
}

OpenError SocketCanPort::describe_failure(const SocketFailure& failure) const {
  switch (failure.what) {
    case Failure::socket:
      return socket_error(failure.error, name_);
    case Failure::no_such_interface:
      return {OpenErrorKind::no_such_interface,
              fmt::format("CAN interface '{}' does not exist (adapter unplugged or misnamed?); CAN interfaces on "
                          "this machine: {}",
                          name_, describe_can_interfaces())};
    case Failure::not_can:
      return {OpenErrorKind::not_can, fmt::format("'{}' is not a CAN interface; CAN interfaces on this machine: {}",
                                                  name_, describe_can_interfaces())};
    case Failure::interface_down:
      return {OpenErrorKind::interface_down, fmt::format("CAN interface '{}' is down; bring it up with: {}", name_,
                                                         bring_up_hint(name_, options_.bitrate))};
    case Failure::bind:
      return {failure.error == EPERM || failure.error == EACCES ? OpenErrorKind::permission_denied
                                                                : OpenErrorKind::system_error,
              fmt::format("cannot bind to CAN interface '{}': {}", name_, errno_text(failure.error))};
    case Failure::filters:
      return {OpenErrorKind::system_error,
              fmt::format("cannot set receive filters on '{}': {}", name_, errno_text(failure.error))};
  }
  return {OpenErrorKind::system_error, fmt::format("cannot open CAN interface '{}'", name_)};
}

void SocketCanPort::close_can_socket() noexcept {
  if (can_fd_ >= 0) {
    if (epoll_fd_ >= 0) {
      epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, can_fd_, nullptr);
    }
    ::close(can_fd_);
    can_fd_ = -1;
  }
}

bool SocketCanPort::apply_filters() noexcept {
  if (can_fd_ < 0) {
    return true;
  }
  std::array<can_filter, kMaxFilters> kernel{};
  for (std::size_t i = 0; i < filter_count_; ++i) {
    const CanFilter& f = filters_[i];
    kernel[i].can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0U);
    // Match the frame format too, so a standard id never passes an extended filter.
    kernel[i].can_mask = f.mask | CAN_EFF_FLAG | CAN_RTR_FLAG;
  }
  if (filter_count_ == 0) {
    kernel[0] = can_filter{0, 0};
  }
  const auto bytes = static_cast<socklen_t>(sizeof(can_filter) * std::max<std::size_t>(filter_count_, 1));
  return setsockopt(can_fd_, SOL_CAN_RAW, CAN_RAW_FILTER, kernel.data(), bytes) == 0;
}

bool SocketCanPort::set_filters(std::span<const CanFilter> filters) noexcept {
  if (filters.size() > kMaxFilters) {
    return false;
  }
  filter_count_ = filters.size();
  std::copy(filters.begin(), filters.end(), filters_.begin());
  return apply_filters();
}

SendStatus SocketCanPort::send(const protocol::CanFrame& frame) noexcept {
  if (can_fd_ < 0 || state_ == BusState::down) {
    ++stats_.send_errors;
    return SendStatus::bus_down;
  }
  if (frame.dlc > 8) {
    ++stats_.send_errors;
    return SendStatus::failed;
  }
  const can_frame out = to_kernel(frame);
  const ssize_t written = ::write(can_fd_, &out, sizeof(out));
  if (written == static_cast<ssize_t>(sizeof(out))) {
    ++stats_.frames_sent;
    return SendStatus::sent;
  }
  const int error = errno;
  if (error == ENOBUFS || error == EAGAIN) {
    ++stats_.tx_queue_full;
    return SendStatus::queue_full;
  }
  ++stats_.send_errors;
  if (error == ENETDOWN || error == ENXIO || error == ENODEV) {
    handle_read_error(error, monotonic_now());
    return SendStatus::bus_down;
  }
  return SendStatus::failed;
}

void SocketCanPort::send_batch(std::span<const protocol::CanFrame> frames, std::span<SendStatus> statuses) noexcept {
  const std::size_t count = std::min(frames.size(), statuses.size());
  Buffers& b = *buffers_;
  std::size_t done = 0;
  while (done < count) {
    std::size_t n = 0;
    while (can_fd_ >= 0 && state_ != BusState::down && n < kBatch && done + n < count && frames[done + n].dlc <= 8) {
      b.tx_frames[n] = to_kernel(frames[done + n]);
      b.tx_iov[n] = iovec{&b.tx_frames[n], sizeof(can_frame)};
      b.tx_headers[n] = mmsghdr{};
      b.tx_headers[n].msg_hdr.msg_iov = &b.tx_iov[n];
      b.tx_headers[n].msg_hdr.msg_iovlen = 1;
      ++n;
    }
    const int sent = n == 0 ? 0 : sendmmsg(can_fd_, b.tx_headers.data(), static_cast<unsigned>(n), MSG_DONTWAIT);
    if (sent <= 0) {
      // Down, a malformed frame, or the first frame refused: send() says which, and counts it.
      statuses[done] = send(frames[done]);
      ++done;
      continue;
    }
    for (int i = 0; i < sent; ++i) {
      statuses[done++] = SendStatus::sent;
      ++stats_.frames_sent;
    }
  }
}

std::size_t SocketCanPort::receive(std::span<ReceivedFrame> out) noexcept {
  const std::int64_t now = monotonic_now();
  drain_netlink(now);
  // Batches until `out` is full or the socket is empty: a short answer means nothing is left.
  std::size_t frames = 0;
  while (can_fd_ >= 0 && frames < out.size()) {
    const std::span<ReceivedFrame> batch = out.subspan(frames, std::min(out.size() - frames, kBatch));
    std::size_t taken = 0;
    const std::size_t read = receive_batch(batch, now, taken);
    frames += taken;
    if (read < batch.size()) {
      break;
    }
  }
  return frames;
}

std::size_t SocketCanPort::receive_batch(std::span<ReceivedFrame> out, std::int64_t now, std::size_t& taken) noexcept {
  Buffers& b = *buffers_;
  const std::size_t want = out.size();
  for (std::size_t i = 0; i < want; ++i) {
    b.iov[i] = iovec{&b.frames[i], sizeof(can_frame)};
    b.headers[i] = mmsghdr{};
    b.headers[i].msg_hdr.msg_iov = &b.iov[i];
    b.headers[i].msg_hdr.msg_iovlen = 1;
    b.headers[i].msg_hdr.msg_control = b.control[i].data();
    b.headers[i].msg_hdr.msg_controllen = kControlBytes;
  }
  const int got = recvmmsg(can_fd_, b.headers.data(), static_cast<unsigned>(want), MSG_DONTWAIT, nullptr);
  if (got < 0) {
    if (errno != EAGAIN && errno != EWOULDBLOCK) {
      handle_read_error(errno, now);
    }
    return 0;
  }
  for (int i = 0; i < got; ++i) {
    const ControlData control = parse_control(b.headers[static_cast<std::size_t>(i)].msg_hdr);
    if (control.has_drop_count && control.drop_count != last_drop_count_) {
      stats_.rx_dropped += control.drop_count - last_drop_count_;
      last_drop_count_ = control.drop_count;
      event(BusEventKind::rx_overflow, 1, now);
    }
    const can_frame& kf = b.frames[static_cast<std::size_t>(i)];
    if ((kf.can_id & CAN_ERR_FLAG) != 0U) {
      ++stats_.error_frames;
      std::array<std::uint8_t, 8> data{};
      std::memcpy(data.data(), kf.data, data.size());
      const ErrorFrameReport report = decode_error_frame(kf.can_id & CAN_ERR_MASK, data, now);
      for (std::size_t e = 0; e < report.count; ++e) {
        events_.push(report.events[e], stats_.events_dropped);
      }
      if (report.has_state) {
        set_state(report.state, now);
      }
      continue;
    }
    ++stats_.frames_received;
    out[taken++] = ReceivedFrame{from_kernel(kf), control.kernel_ns, now};
  }
  return static_cast<std::size_t>(got);
}

std::size_t SocketCanPort::take_events(std::span<BusEvent> out) noexcept { return events_.take(out); }

void SocketCanPort::drain_netlink(std::int64_t now) noexcept {
  auto& buffer = buffers_->netlink;
  std::array<LinkChange, 32> changes{};
  while (true) {
    const ssize_t got = recv(netlink_fd_, buffer.data(), buffer.size(), MSG_DONTWAIT);
    if (got <= 0) {
      return;
    }
    const std::size_t n = parse_link_changes(buffer.data(), static_cast<std::size_t>(got), changes);
    for (std::size_t i = 0; i < n; ++i) {
      handle_link(changes[i].type, changes[i].index, changes[i].flags, changes[i].name.data(), now);
    }
  }
}

void SocketCanPort::handle_link(unsigned type, int index, unsigned flags, std::string_view ifname,
                                std::int64_t now) noexcept {
  const bool ours = (can_fd_ >= 0 && index == ifindex_) || ifname == name_;
  if (!ours) {
    return;
  }
  if (type == RTM_DELLINK) {
    if (can_fd_ >= 0) {
      close_can_socket();
      set_state(BusState::down, now);
      event(BusEventKind::interface_gone, 0, now);
    }
    return;
  }
  const bool up = (flags & IFF_UP) != 0U;
  if (can_fd_ < 0) {
    // The adapter is back (same name, maybe a new index): reopen when it is up.
    if (up && !bind_socket().has_value()) {
      epoll_event watch{};
      watch.events = EPOLLIN;
      watch.data.fd = can_fd_;
      epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, can_fd_, &watch);
      ++stats_.reopens;
      event(BusEventKind::reopened, 0, now);
      set_state(BusState::error_active, now);
    }
    return;
  }
  if (!up && state_ != BusState::down) {
    set_state(BusState::down, now);
    event(BusEventKind::interface_down, 0, now);
  } else if (up && state_ == BusState::down) {
    event(BusEventKind::interface_up, 0, now);
    set_state(BusState::error_active, now);
  }
}

void SocketCanPort::handle_read_error(int error, std::int64_t now) noexcept {
  if (error == ENETDOWN && state_ != BusState::down) {
    set_state(BusState::down, now);
    event(BusEventKind::interface_down, 0, now);
  } else if (error == ENODEV || error == ENXIO) {
    close_can_socket();
    if (state_ != BusState::down) {
      set_state(BusState::down, now);
    }
    event(BusEventKind::interface_gone, 0, now);
  }
}

void SocketCanPort::set_state(BusState state, std::int64_t now) noexcept {
  if (state != state_) {
    state_ = state;
    event(BusEventKind::state_changed, static_cast<std::uint32_t>(state), now);
  }
}

void SocketCanPort::event(BusEventKind kind, std::uint32_t detail, std::int64_t now) noexcept {
  events_.push(BusEvent{kind, detail, now}, stats_.events_dropped);
}

}  // namespace robstride::can
