// SPDX-License-Identifier: Apache-2.0
// SerialPort against a pseudo-terminal standing in for the USB-CAN adapter: frames both ways in the
// AT framing, software filters, wait_fd, an unplug (the master closed) and a replug at the same path.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "robstride/can/serial_port.hpp"

using namespace robstride::can;
using robstride::protocol::CanFrame;

namespace {

// The adapter's side of a pty, and the slave's path the port opens.
struct FakeAdapter {
  int master = -1;
  std::string slave;

  FakeAdapter() {
    master = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
    REQUIRE(master >= 0);
    REQUIRE(::grantpt(master) == 0);
    REQUIRE(::unlockpt(master) == 0);
    slave = ::ptsname(master);  // NOLINT(concurrency-mt-unsafe): one thread
  }
  FakeAdapter(const FakeAdapter&) = delete;
  FakeAdapter& operator=(const FakeAdapter&) = delete;
  FakeAdapter(FakeAdapter&&) = delete;
  FakeAdapter& operator=(FakeAdapter&&) = delete;
  ~FakeAdapter() { unplug(); }

  void unplug() {
    if (master >= 0) {
      ::close(master);
      master = -1;
    }
  }
  void write_bytes(std::span<const std::uint8_t> bytes) const {
    REQUIRE(::write(master, bytes.data(), bytes.size()) == static_cast<ssize_t>(bytes.size()));
  }
  void write_frame(const CanFrame& f) const { write_bytes(encode_at_frame(f).view()); }
  std::vector<std::uint8_t> read_bytes(std::size_t want) const {
    std::vector<std::uint8_t> got;
    for (int i = 0; i < 2000 && got.size() < want; ++i) {
      pollfd p{master, POLLIN, 0};
      ::poll(&p, 1, 10);
      std::array<std::uint8_t, 256> chunk{};
      const ssize_t n = ::read(master, chunk.data(), chunk.size());
      if (n > 0) {
        got.insert(got.end(), chunk.begin(), chunk.begin() + n);
      }
    }
    return got;
  }
};

CanFrame frame(std::uint32_t id, bool extended = true) {
  CanFrame f;
  f.id = id;
  f.extended = extended;
  f.data = {1, 2, 3, 4, 5, 6, 7, 8};
  return f;
}

bool readable(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) == 1;
}

// Receives until `count` frames came (bounded: the bound only ends a failing run).
std::vector<ReceivedFrame> receive_frames(SerialPort& port, std::size_t count) {
  std::vector<ReceivedFrame> got;
  std::array<ReceivedFrame, 16> out{};
  for (int i = 0; i < 2000 && got.size() < count; ++i) {
    readable(port.wait_fd(), 10);
    const std::size_t n = port.receive(out);
    got.insert(got.end(), out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n));
  }
  return got;
}

std::vector<BusEvent> events_until(SerialPort& port, BusEventKind wanted) {
  std::vector<BusEvent> seen;
  std::array<ReceivedFrame, 16> frames{};
  std::array<BusEvent, 16> out{};
  for (int i = 0; i < 3000; ++i) {
    readable(port.wait_fd(), 10);
    port.receive(frames);
    const std::size_t n = port.take_events(out);
    seen.insert(seen.end(), out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n));
    if (std::any_of(seen.begin(), seen.end(), [wanted](const BusEvent& e) { return e.kind == wanted; })) {
      break;
    }
  }
  return seen;
}

bool has(const std::vector<BusEvent>& events, BusEventKind kind) {
  return std::any_of(events.begin(), events.end(), [kind](const BusEvent& e) { return e.kind == kind; });
}

}  // namespace

TEST_CASE("serial port: frames from the adapter arrive whole, split across writes, and wake wait_fd") {
  FakeAdapter adapter;
  auto port = SerialPort::open(adapter.slave, {});
  REQUIRE(port.ok());
  CHECK(port.value()->name() == "serial:" + adapter.slave);
  CHECK_FALSE(readable(port.value()->wait_fd(), 0));
  const auto a = encode_at_frame(frame(0x0200FD01));
  adapter.write_bytes(a.view().subspan(0, 5));
  adapter.write_bytes(a.view().subspan(5));
  adapter.write_frame(frame(0x0FD, false));
  CHECK(readable(port.value()->wait_fd(), 5000));
  const auto got = receive_frames(*port.value(), 2);
  REQUIRE(got.size() == 2);
  CHECK(got[0].frame == frame(0x0200FD01));
  CHECK(got[1].frame == frame(0x0FD, false));
  CHECK(got[0].monotonic_ns > 0);
  CHECK(port.value()->stats().frames_received == 2);
  CHECK(port.value()->state() == BusState::error_active);  // reading everything is not a hang-up
  std::array<BusEvent, 8> events{};
  CHECK(port.value()->take_events(events) == 0);
}

TEST_CASE("serial port: a frame sent reaches the adapter in the AT framing") {
  FakeAdapter adapter;
  auto port = SerialPort::open(adapter.slave, {});
  REQUIRE(port.ok());
  REQUIRE(port.value()->send(frame(0x0300FD01)) == SendStatus::sent);
  const auto expected = encode_at_frame(frame(0x0300FD01));
  const auto bytes = adapter.read_bytes(expected.size);
  CHECK(std::vector<std::uint8_t>(expected.view().begin(), expected.view().end()) == bytes);
}

TEST_CASE("serial port: at most a few milliseconds of frames wait for the link, then queue_full") {
  FakeAdapter adapter;
  auto port = SerialPort::open(adapter.slave, {});
  REQUIRE(port.ok());
  int sent = 0;
  SendStatus status = SendStatus::sent;
  for (int i = 0; i < 10'000 && status == SendStatus::sent; ++i) {
    status = port.value()->send(frame(0x0300FD01));
    sent += status == SendStatus::sent ? 1 : 0;
  }
  CHECK(status == SendStatus::queue_full);
  // 512 bytes the 921600-baud link has not carried yet: about 30 frames, not the pty's 20 KiB.
  CHECK(sent >= 20);
  CHECK(sent < 1000);  // a preempted test thread lets the link drain a little more, never 20 KiB
  CHECK(port.value()->stats().tx_queue_full == 1);
  adapter.read_bytes(static_cast<std::size_t>(sent) * 17);  // the adapter catches up
  bool again = false;
  for (int i = 0; i < 1000 && !again; ++i) {  // as the link drains, there is room again
    again = port.value()->send(frame(0x0300FD01)) == SendStatus::sent;
    if (!again) {
      readable(adapter.master, 1);
    }
  }
  CHECK(again);
}

TEST_CASE("serial port: filters apply in the port, a tty has none of its own") {
  FakeAdapter adapter;
  SerialOptions options;
  options.filters = {CanFilter{0x0000FD00, 0x0000FF00, true}};
  auto port = SerialPort::open(adapter.slave, options);
  REQUIRE(port.ok());
  adapter.write_frame(frame(0x0200AA01));    // to another host
  adapter.write_frame(frame(0x0FD, false));  // a standard frame
  adapter.write_frame(frame(0x0200FD01));
  const auto got = receive_frames(*port.value(), 1);
  REQUIRE(got.size() == 1);
  CHECK(got[0].frame.id == 0x0200FD01);
}

TEST_CASE("serial port: an unplug reports interface_gone and the port is down, a replug reopens it") {
  const auto dir = std::filesystem::temp_directory_path() / ("serial-port-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto link = dir / "ttyUSB-adapter";
  auto first = std::make_unique<FakeAdapter>();
  std::filesystem::create_symlink(first->slave, link);
  auto port = SerialPort::open(link.string(), {});
  REQUIRE(port.ok());
  std::filesystem::remove(link);  // as udev does when the adapter goes
  first->unplug();
  const auto gone = events_until(*port.value(), BusEventKind::interface_gone);
  CHECK(has(gone, BusEventKind::interface_gone));
  CHECK(port.value()->state() == BusState::down);
  CHECK(port.value()->send(frame(0x0300FD01)) == SendStatus::bus_down);
  FakeAdapter second;  // the device is back, at the same (by-id) path
  std::filesystem::create_symlink(second.slave, link);
  const auto back = events_until(*port.value(), BusEventKind::reopened);
  CHECK(has(back, BusEventKind::reopened));
  CHECK(port.value()->state() == BusState::error_active);
  CHECK(port.value()->stats().reopens == 1);
  second.write_frame(frame(0x0200FD01));
  CHECK(receive_frames(*port.value(), 1).size() == 1);
  std::filesystem::remove_all(dir);
}

TEST_CASE("serial port: opening says what is wrong and what to do") {
  const auto missing = SerialPort::open("/dev/ttyUSB-robstride-none", {});
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().kind == OpenErrorKind::no_such_interface);
  CHECK_THAT(missing.error().message, Catch::Contains("plugged in") && Catch::Contains("/dev/serial/by-id"));
  const auto not_tty = SerialPort::open("/dev/null", {});
  REQUIRE_FALSE(not_tty.ok());
  CHECK(not_tty.error().kind == OpenErrorKind::not_can);
  CHECK_THAT(not_tty.error().message, Catch::Contains("not a serial port"));
  SerialOptions odd;
  odd.baud = 12345;
  const auto baud = SerialPort::open("/dev/null", odd);
  REQUIRE_FALSE(baud.ok());
  CHECK_THAT(baud.error().message, Catch::Contains("baud 12345") && Catch::Contains("921600"));
}
