// SPDX-License-Identifier: Apache-2.0
#include "robstride/sim/pty_adapter_port.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "robstride/clock/clock.hpp"

namespace robstride::sim {

namespace {

// strerror() is not thread-safe; the simulator's bus thread runs beside this.
std::string error_text(int error) {
  std::array<char, 128> buffer{};
  return ::strerror_r(error, buffer.data(), buffer.size());
}

}  // namespace

PtyAdapterPort::PtyAdapterPort(std::string link, LineNoise noise)
    : link_(std::move(link)), noise_(noise), random_(noise.seed) {
  master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) {
    throw std::runtime_error(fmt::format("cannot make a pseudo-terminal: {}", error_text(errno)));
  }
  std::array<char, 128> slave_path{};
  if (::ptsname_r(master_, slave_path.data(), slave_path.size()) != 0) {
    throw std::runtime_error(fmt::format("cannot name the pseudo-terminal: {}", error_text(errno)));
  }
  slave_ = ::open(slave_path.data(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  termios raw{};
  if (slave_ < 0 || ::tcgetattr(slave_, &raw) != 0) {
    throw std::runtime_error(fmt::format("cannot open {}: {}", slave_path.data(), error_text(errno)));
  }
  ::cfmakeraw(&raw);
  ::tcsetattr(slave_, TCSANOW, &raw);
  std::error_code ec;
  if (std::filesystem::is_symlink(link_, ec)) {
    std::filesystem::remove(link_, ec);
  }
  std::filesystem::create_symlink(slave_path.data(), link_, ec);
  if (ec) {
    throw std::runtime_error(fmt::format("cannot link {} to {}: {}", link_, slave_path.data(), ec.message()));
  }
}

PtyAdapterPort::~PtyAdapterPort() {
  std::error_code ec;
  std::filesystem::remove(link_, ec);
  for (const int fd : {slave_, master_}) {
    if (fd >= 0) {
      ::close(fd);
    }
  }
}

bool PtyAdapterPort::write_all(std::span<const std::uint8_t> bytes) const noexcept {
  return ::write(master_, bytes.data(), bytes.size()) == static_cast<ssize_t>(bytes.size());
}

void PtyAdapterPort::write_noise() noexcept {
  std::array<std::uint8_t, 12> junk{};
  const auto length = std::uniform_int_distribution<std::size_t>(1, junk.size())(random_);
  for (std::size_t k = 0; k < length; ++k) {
    junk[k] = static_cast<std::uint8_t>(std::uniform_int_distribution<int>(0, 255)(random_));
  }
  if (length >= 2 && std::bernoulli_distribution(0.3)(random_)) {
    junk[length - 2] = 'A';  // a false start: the decoder must not take the real frame after it for its tail
    junk[length - 1] = 'T';
  }
  write_all(std::span<const std::uint8_t>(junk.data(), length));
  ++noisy_frames_;
}

can::SendStatus PtyAdapterPort::send(const robstride::protocol::CanFrame& frame) noexcept {
  const can::AtFrameBytes at = can::encode_at_frame(frame);
  const std::span<const std::uint8_t> bytes(at.bytes.data(), at.size);
  bool written = false;
  if (noise_.probability > 0 && std::bernoulli_distribution(noise_.probability)(random_)) {
    write_noise();
    const std::size_t cut = std::uniform_int_distribution<std::size_t>(1, at.size - 1)(random_);
    written = write_all(bytes.first(cut)) && write_all(bytes.subspan(cut));
  } else {
    written = write_all(bytes);
  }
  if (!written) {
    ++stats_.tx_queue_full;  // nobody reads the tty: the adapter drops, as a real one does
    return can::SendStatus::queue_full;
  }
  ++stats_.frames_sent;
  return can::SendStatus::sent;
}

std::size_t PtyAdapterPort::receive(std::span<can::ReceivedFrame> out) noexcept {
  std::array<std::uint8_t, 512> chunk{};
  std::size_t count = 0;
  const std::int64_t now = robstride::MonotonicClock{}.now_ns();
  while (count < out.size()) {
    // At most as many bytes as the shortest frames that still fit: nothing decoded is dropped.
    constexpr std::size_t kShortestFrame = 9;
    const ssize_t n = ::read(master_, chunk.data(), std::min(chunk.size(), (out.size() - count) * kShortestFrame));
    if (n <= 0) {
      break;
    }
    decoder_.feed(std::span<const std::uint8_t>(chunk.data(), static_cast<std::size_t>(n)),
                  [&](const robstride::protocol::CanFrame& frame) {
                    if (count < out.size()) {
                      out[count++] = can::ReceivedFrame{frame, 0, now};
                    } else {
                      ++stats_.rx_dropped;
                    }
                  });
  }
  stats_.frames_received += count;
  return count;
}

}  // namespace robstride::sim
