// SPDX-License-Identifier: Apache-2.0
#include "robstride/can/serial_port.hpp"

#include <asm/termbits.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

#include "errno_text.hpp"
#include "robstride/clock/clock.hpp"

namespace robstride::can {

namespace {

constexpr std::array<std::uint32_t, 6> kBauds{115200, 230400, 460800, 921600, 1000000, 2000000};
constexpr std::int64_t kFirstReopenNs = 100'000'000;
constexpr std::int64_t kLastReopenNs = 2'000'000'000;
constexpr std::size_t kReadChunk = 512;
constexpr double kBitsPerByte = 10;  // 8N1

std::int64_t monotonic_now() noexcept { return MonotonicClock{}.now_ns(); }

bool device_gone(int error) noexcept { return error == EIO || error == ENODEV || error == ENXIO || error == EBADF; }

}  // namespace

bool serial_baud_accepted(std::uint32_t baud) noexcept {
  return std::find(kBauds.begin(), kBauds.end(), baud) != kBauds.end();
}

std::string_view serial_baud_list() noexcept { return "115200, 230400, 460800, 921600, 1000000, 2000000"; }

SerialPort::SerialPort(std::string path, const SerialOptions& options)
    : path_(std::move(path)), name_("serial:" + path_), options_(options) {
  filter_count_ = std::min(options.filters.size(), kMaxFilters);
  std::copy_n(options.filters.begin(), filter_count_, filters_.begin());
}

SerialPort::~SerialPort() {
  for (const int fd : {tty_fd_, wake_fd_, epoll_fd_}) {
    if (fd >= 0) {
      ::close(fd);
    }
  }
}

Result<std::unique_ptr<SerialPort>, OpenError> SerialPort::open(std::string_view path, const SerialOptions& options) {
  if (!serial_baud_accepted(options.baud)) {
    return OpenError{OpenErrorKind::system_error,
                     fmt::format("baud {} is not one the adapter runs at ({}); RobStride's USB-CAN adapter uses 921600",
                                 options.baud, serial_baud_list())};
  }
  std::unique_ptr<SerialPort> port(new SerialPort(std::string(path), options));
  port->epoll_fd_ = ::epoll_create1(EPOLL_CLOEXEC);
  port->wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (port->epoll_fd_ < 0 || port->wake_fd_ < 0) {
    return OpenError{OpenErrorKind::system_error,
                     fmt::format("serial port {}: cannot create its epoll or eventfd: {}", path, errno_text(errno))};
  }
  epoll_event wake{};
  wake.events = EPOLLIN;
  wake.data.fd = port->wake_fd_;
  ::epoll_ctl(port->epoll_fd_, EPOLL_CTL_ADD, port->wake_fd_, &wake);
  int error = 0;
  const int fd = port->open_tty(error);
  if (fd < 0) {
    switch (error) {
      case ENOENT:
      case ENODEV:
      case ENXIO:
        return OpenError{OpenErrorKind::no_such_interface,
                         fmt::format("serial port {} does not exist: is the USB-CAN adapter plugged in? (ls -l "
                                     "/dev/serial/by-id/ names it by serial number)",
                                     path)};
      case EACCES:
      case EPERM:
        return OpenError{OpenErrorKind::permission_denied,
                         fmt::format("serial port {}: permission denied: add the user to the group that owns it "
                                     "(usually dialout: sudo usermod -aG dialout USER, then log in again)",
                                     path)};
      case EBUSY:
        return OpenError{OpenErrorKind::system_error,
                         fmt::format("serial port {} is in use by another program (it is opened exclusively): "
                                     "fuser -v {} says which",
                                     path, path)};
      case ENOTTY:
        return OpenError{OpenErrorKind::not_can,
                         fmt::format("{} is not a serial port (no terminal settings): give the adapter's tty, "
                                     "e.g. serial:/dev/ttyUSB0",
                                     path)};
      default:
        return OpenError{OpenErrorKind::system_error,
                         fmt::format("serial port {}: cannot open it: {}", path, errno_text(error))};
    }
  }
  port->attach(fd);
  return port;
}

int SerialPort::open_tty(int& error) noexcept {
  const int fd = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    error = errno;
    return -1;
  }
  // termios2 takes any rate (921600 has no portable Bxxx everywhere): raw 8N1, no flow control.
  termios2 tio{};
  if (::ioctl(fd, TCGETS2, &tio) != 0 || ::ioctl(fd, TIOCEXCL) != 0) {
    error = errno;
    ::close(fd);
    return -1;
  }
  tio.c_iflag = 0;
  tio.c_oflag = 0;
  tio.c_lflag = 0;
  tio.c_cflag = CS8 | CREAD | CLOCAL | BOTHER;
  tio.c_ispeed = options_.baud;
  tio.c_ospeed = options_.baud;
  // VMIN 1: a read with nothing waiting fails with EAGAIN, so end-of-file (0) means the device hung up.
  tio.c_cc[VMIN] = 1;
  tio.c_cc[VTIME] = 0;
  if (::ioctl(fd, TCSETS2, &tio) != 0) {
    error = errno;
    ::close(fd);
    return -1;
  }
  ::ioctl(fd, TCFLSH, TCIOFLUSH);  // bytes left from before are no frame of ours
  return fd;
}

void SerialPort::attach(int fd) noexcept {
  tty_fd_ = fd;
  decoder_.reset();
  tx_count_ = 0;
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.fd = fd;
  ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, fd, &ev);
  want_write_ = false;
  state_ = BusState::error_active;
  reopen_backoff_ns_ = kFirstReopenNs;
}

void SerialPort::event(BusEventKind kind, std::uint32_t detail, std::int64_t now) noexcept {
  events_.push(BusEvent{kind, detail, now}, stats_.events_dropped);
}

void SerialPort::lose_device(std::int64_t now) noexcept {
  if (tty_fd_ < 0) {
    return;
  }
  ::epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, tty_fd_, nullptr);
  ::close(tty_fd_);
  tty_fd_ = -1;
  decoder_.reset();
  tx_count_ = 0;
  state_ = BusState::down;
  event(BusEventKind::interface_gone, 0, now);
  event(BusEventKind::state_changed, static_cast<std::uint32_t>(BusState::down), now);
  next_reopen_ns_ = now + reopen_backoff_ns_;
}

void SerialPort::try_reopen(std::int64_t now) noexcept {
  if (tty_fd_ >= 0 || now < next_reopen_ns_) {
    return;
  }
  int error = 0;
  const int fd = open_tty(error);
  if (fd < 0) {
    reopen_backoff_ns_ = std::min(reopen_backoff_ns_ * 2, kLastReopenNs);
    next_reopen_ns_ = now + reopen_backoff_ns_;
    return;
  }
  attach(fd);
  ++stats_.reopens;
  event(BusEventKind::reopened, 0, now);
  event(BusEventKind::state_changed, static_cast<std::uint32_t>(BusState::error_active), now);
}

SendStatus SerialPort::send(const protocol::CanFrame& frame) noexcept {
  const std::int64_t now = monotonic_now();
  try_reopen(now);
  if (tty_fd_ < 0) {
    return SendStatus::bus_down;
  }
  const AtFrameBytes at = encode_at_frame(frame);
  int queued = 0;
  const bool known = ::ioctl(tty_fd_, TIOCOUTQ, &queued) == 0;
  const double drained = static_cast<double>(now - link_backlog_ns_) * 1e-9 * options_.baud / kBitsPerByte;
  link_backlog_bytes_ = std::max(0.0, link_backlog_bytes_ - drained);
  link_backlog_ns_ = now;
  if (tx_count_ + at.size > tx_.size() || (known && queued > kMaxOutputQueueBytes) ||
      link_backlog_bytes_ + static_cast<double>(at.size) > kMaxLinkBacklogBytes) {
    ++stats_.tx_queue_full;
    return SendStatus::queue_full;
  }
  link_backlog_bytes_ += static_cast<double>(at.size);
  for (const std::uint8_t b : at.view()) {
    tx_[(tx_head_ + tx_count_++) % tx_.size()] = b;
  }
  flush_tx(now);
  if (tty_fd_ < 0) {
    return SendStatus::bus_down;
  }
  ++stats_.frames_sent;
  return SendStatus::sent;
}

void SerialPort::flush_tx(std::int64_t now) noexcept {
  while (tx_count_ > 0 && tty_fd_ >= 0) {
    const std::size_t contiguous = std::min(tx_count_, tx_.size() - tx_head_);
    const ssize_t n = ::write(tty_fd_, tx_.data() + tx_head_, contiguous);
    if (n < 0) {
      if (errno == EINTR) {
        continue;
      }
      if (errno != EAGAIN) {
        ++stats_.send_errors;
        if (device_gone(errno)) {
          lose_device(now);
        }
      }
      break;
    }
    tx_head_ = (tx_head_ + static_cast<std::size_t>(n)) % tx_.size();
    tx_count_ -= static_cast<std::size_t>(n);
  }
  const bool want_write = tx_count_ > 0 && tty_fd_ >= 0;
  if (want_write != want_write_ && tty_fd_ >= 0) {
    epoll_event ev{};
    ev.events = EPOLLIN | (want_write ? EPOLLOUT : 0U);
    ev.data.fd = tty_fd_;
    ::epoll_ctl(epoll_fd_, EPOLL_CTL_MOD, tty_fd_, &ev);
    want_write_ = want_write;
  }
}

bool SerialPort::accepted(const protocol::CanFrame& frame) const noexcept {
  if (filter_count_ == 0) {
    return true;
  }
  return std::any_of(
      filters_.begin(), filters_.begin() + static_cast<std::ptrdiff_t>(filter_count_),
      [&frame](const CanFilter& f) { return f.extended == frame.extended && (frame.id & f.mask) == (f.id & f.mask); });
}

void SerialPort::read_tty(std::int64_t now) noexcept {
  std::array<std::uint8_t, kReadChunk> chunk{};
  while (tty_fd_ >= 0 && pending_count_ < kPending) {
    const ssize_t n = ::read(tty_fd_, chunk.data(), chunk.size());
    if (n == 0) {
      lose_device(now);  // a hung-up tty reads end-of-file
      return;
    }
    if (n < 0) {
      if (errno == EINTR) {
        continue;
      }
      if (errno != EAGAIN && device_gone(errno)) {
        lose_device(now);
      }
      return;
    }
    decoder_.feed(std::span<const std::uint8_t>(chunk.data(), static_cast<std::size_t>(n)),
                  [this, now](const protocol::CanFrame& frame) {
                    if (!accepted(frame)) {
                      return;
                    }
                    if (pending_count_ == kPending) {
                      ++stats_.rx_dropped;
                      return;
                    }
                    pending_[(pending_head_ + pending_count_++) % kPending] = ReceivedFrame{frame, 0, now};
                  });
  }
}

std::size_t SerialPort::receive(std::span<ReceivedFrame> out) noexcept {
  const std::int64_t now = monotonic_now();
  try_reopen(now);
  flush_tx(now);
  read_tty(now);
  std::size_t n = 0;
  while (n < out.size() && pending_count_ > 0) {
    out[n++] = pending_[pending_head_];
    pending_head_ = (pending_head_ + 1) % kPending;
    --pending_count_;
  }
  stats_.frames_received += n;
  update_wake();
  return n;
}

std::size_t SerialPort::take_events(std::span<BusEvent> out) noexcept {
  const std::size_t n = events_.take(out);
  update_wake();
  return n;
}

void SerialPort::update_wake() noexcept {
  const bool waiting = pending_count_ > 0 || !events_.empty();
  if (waiting && !wake_set_) {
    const std::uint64_t one = 1;
    wake_set_ = ::write(wake_fd_, &one, sizeof one) == sizeof one;
  } else if (!waiting && wake_set_) {
    std::uint64_t value = 0;
    wake_set_ = ::read(wake_fd_, &value, sizeof value) != sizeof value;
  }
}

bool SerialPort::set_filters(std::span<const CanFilter> filters) noexcept {
  if (filters.size() > kMaxFilters) {
    return false;
  }
  filter_count_ = filters.size();
  std::copy(filters.begin(), filters.end(), filters_.begin());
  return true;
}

}  // namespace robstride::can
