// SPDX-License-Identifier: Apache-2.0
// The SocketCAN backend on a real kernel CAN stack (vcan0), with can-utils'
// candump and cansend as independent peers.
#include <catch2/catch.hpp>

#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>

#include "robstride/can/frame_text.hpp"
#include "robstride/can/socketcan_port.hpp"
#include "write_shim.hpp"

using namespace robstride::can;
using robstride::protocol::CanFrame;

namespace {

constexpr const char* kBus = "vcan0";

// NOLINTNEXTLINE(cert-env33-c,concurrency-mt-unsafe): tests drive ip(8) and can-utils
void shell(const std::string& command) { REQUIRE(std::system(command.c_str()) == 0); }

std::unique_ptr<SocketCanPort> open_bus(const SocketCanOptions& options = {}) {
  auto port = SocketCanPort::open(kBus, options);
  if (!port.ok()) {
    FAIL(port.error().message);
  }
  return std::move(port).value();
}

CanFrame frame(std::uint32_t id, std::uint8_t first = 0) {
  CanFrame f;
  f.id = id;
  f.data[0] = first;
  return f;
}

// Polls the port until `done` holds; the timeout only bounds a failing test.
template <typename Done>
bool pump_until(Port& port, Done&& done, std::vector<ReceivedFrame>& frames, std::vector<BusEvent>& events) {
  std::array<ReceivedFrame, 32> got{};
  std::array<BusEvent, 16> ev{};
  for (int round = 0; round < 200; ++round) {
    if (done()) {
      return true;
    }
    pollfd p{port.wait_fd(), POLLIN, 0};
    poll(&p, 1, 50);
    const std::size_t n = port.receive(got);
    frames.insert(frames.end(), got.begin(), got.begin() + static_cast<std::ptrdiff_t>(n));
    const std::size_t e = port.take_events(ev);
    events.insert(events.end(), ev.begin(), ev.begin() + static_cast<std::ptrdiff_t>(e));
  }
  return done();
}

bool has_event(const std::vector<BusEvent>& events, BusEventKind kind) {
  return std::any_of(events.begin(), events.end(), [kind](const BusEvent& e) { return e.kind == kind; });
}

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

TEST_CASE("opening a missing interface names the CAN interfaces that exist") {
  const auto result = SocketCanPort::open("can7", {});
  REQUIRE_FALSE(result.ok());
  CHECK(result.error().kind == OpenErrorKind::no_such_interface);
  CHECK_THAT(result.error().message, Catch::Contains("'can7' does not exist") && Catch::Contains("vcan0"));
}

TEST_CASE("opening a down interface prints the command that brings it up") {
  shell("ip link set vcan0 down");
  const auto result = SocketCanPort::open(kBus, {});
  shell("ip link set vcan0 up");
  REQUIRE_FALSE(result.ok());
  CHECK(result.error().kind == OpenErrorKind::interface_down);
  CHECK_THAT(result.error().message, Catch::Contains("ip link set vcan0 up"));
}

TEST_CASE("a frame the port sends is seen by candump") {
  auto port = open_bus();
  FILE* dump = popen("candump -n 1 -L vcan0,0A1B2C3D:1FFFFFFF", "r");
  REQUIRE(dump != nullptr);
  // candump may not be listening yet: send until it has seen one frame and exited.
  const int fd = fileno(dump);
  std::string line;
  for (int i = 0; i < 200 && line.empty(); ++i) {
    REQUIRE(port->send(frame(0x0A1B2C3D, 0x42)) == SendStatus::sent);
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 20) == 1) {
      std::array<char, 256> buffer{};
      if (fgets(buffer.data(), buffer.size(), dump) != nullptr) {
        line = buffer.data();
      }
    }
  }
  pclose(dump);
  const auto parsed = parse_frame_text(line);
  REQUIRE(parsed.ok());
  CHECK(parsed->frame == frame(0x0A1B2C3D, 0x42));
  CHECK(parsed->interface == "vcan0");
}

TEST_CASE("a frame from cansend arrives with a kernel timestamp") {
  auto port = open_bus();
  const std::int64_t before = realtime_ns();
  shell("cansend vcan0 02000AFD#A6D4808C7FFF0140");
  std::vector<ReceivedFrame> frames;
  std::vector<BusEvent> events;
  REQUIRE(pump_until(
      *port, [&] { return !frames.empty(); }, frames, events));
  CHECK(frames[0].frame.id == 0x02000AFD);
  CHECK(frames[0].frame.extended);
  CHECK(frames[0].frame.data == std::array<std::uint8_t, 8>{0xA6, 0xD4, 0x80, 0x8C, 0x7F, 0xFF, 0x01, 0x40});
  CHECK(frames[0].kernel_time_ns >= before);
  CHECK(frames[0].kernel_time_ns <= realtime_ns());
  CHECK(frames[0].monotonic_ns > 0);
}

TEST_CASE("kernel filters pass only the configured motors' replies") {
  SocketCanOptions options;
  options.filters = {CanFilter{0x0A00, 0xFF00, true}};
  auto port = open_bus(options);
  shell("cansend vcan0 02000BFD#01; cansend vcan0 00A#02; cansend vcan0 02000AFD#03");
  std::vector<ReceivedFrame> frames;
  std::vector<BusEvent> events;
  REQUIRE(pump_until(
      *port, [&] { return !frames.empty(); }, frames, events));
  // Frames arrive in order, so the two earlier ones would be here if they had passed.
  REQUIRE(frames.size() == 1);
  CHECK(frames[0].frame.id == 0x02000AFD);
  CHECK(frames[0].frame.data[0] == 0x03);
}

TEST_CASE("a frame sent by another process reaches this one, every frame in order") {
  auto port = open_bus();
  constexpr int kFrames = 200;
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    auto sender = SocketCanPort::open(kBus, {});
    int sent = 0;
    for (int i = 0; sender.ok() && i < kFrames; ++i) {
      sent += sender.value()->send(frame(0x1000000 | static_cast<std::uint32_t>(i))) == SendStatus::sent ? 1 : 0;
    }
    _exit(sent == kFrames ? 0 : 1);
  }
  std::vector<ReceivedFrame> frames;
  std::vector<BusEvent> events;
  pump_until(
      *port, [&] { return frames.size() >= kFrames; }, frames, events);
  int status = 0;
  waitpid(child, &status, 0);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  REQUIRE(frames.size() == kFrames);
  for (int i = 0; i < kFrames; ++i) {
    CHECK(frames[static_cast<std::size_t>(i)].frame.id == (0x1000000U | static_cast<std::uint32_t>(i)));
  }
}

TEST_CASE("a full transmit queue is reported and counted without blocking, then traffic resumes") {
  auto port = open_bus();
  write_shim::failure_errno = ENOBUFS;
  write_shim::failures_left = 3;
  CHECK(port->send(frame(0x1)) == SendStatus::queue_full);
  CHECK(port->send(frame(0x1)) == SendStatus::queue_full);
  write_shim::failure_errno = EAGAIN;
  CHECK(port->send(frame(0x1)) == SendStatus::queue_full);
  CHECK(port->send(frame(0x1)) == SendStatus::sent);
  CHECK(port->stats().tx_queue_full == 3);
  CHECK(port->stats().frames_sent == 1);
  CHECK(port->stats().send_errors == 0);
}

TEST_CASE("a flood through a shrunken txqueuelen loses nothing unaccounted") {
  shell("ip link set vcan0 txqueuelen 1");
  SocketCanOptions small_buffer;
  small_buffer.receive_buffer_bytes = 4096;
  auto receiver = open_bus(small_buffer);
  auto sender = open_bus();
  constexpr int kFrames = 5000;
  int sent = 0;
  int full = 0;
  for (int i = 0; i < kFrames; ++i) {
    const SendStatus s = sender->send(frame(0x2000000));
    REQUIRE((s == SendStatus::sent || s == SendStatus::queue_full));
    (s == SendStatus::sent ? sent : full)++;
  }
  // The kernel reports drops on the next frame it queues: read what the flood
  // left, then send one marker into the empty buffer and stop at it.
  std::vector<ReceivedFrame> frames;
  std::vector<BusEvent> events;
  std::array<ReceivedFrame, 32> got{};
  for (std::size_t n = receiver->receive(got); n > 0; n = receiver->receive(got)) {
    frames.insert(frames.end(), got.begin(), got.begin() + static_cast<std::ptrdiff_t>(n));
  }
  const CanFrame marker = frame(0x2000001);
  REQUIRE(sender->send(marker) == SendStatus::sent);
  const bool marker_seen = pump_until(
      *receiver, [&] { return !frames.empty() && frames.back().frame == marker; }, frames, events);
  shell("ip link set vcan0 txqueuelen 1000");
  REQUIRE(marker_seen);
  const auto flood_received = static_cast<std::size_t>(
      std::count_if(frames.begin(), frames.end(), [](const ReceivedFrame& f) { return f.frame.id == 0x2000000; }));
  INFO("sent " << sent << ", queue full " << full << ", received " << flood_received << ", dropped by the kernel "
               << receiver->stats().rx_dropped);
  CHECK(sent + full == kFrames);
  CHECK(flood_received + receiver->stats().rx_dropped == static_cast<std::size_t>(sent));
  CHECK(sender->stats().tx_queue_full == static_cast<std::uint64_t>(full));
  if (receiver->stats().rx_dropped > 0) {
    CHECK(has_event(events, BusEventKind::rx_overflow));
  }
}

TEST_CASE("an interface taken down and up while open is reported both ways") {
  auto port = open_bus();
  std::vector<ReceivedFrame> frames;
  std::vector<BusEvent> events;
  shell("ip link set vcan0 down");
  REQUIRE(pump_until(
      *port, [&] { return has_event(events, BusEventKind::interface_down); }, frames, events));
  CHECK(port->state() == BusState::down);
  CHECK(port->send(frame(0x1)) == SendStatus::bus_down);
  shell("ip link set vcan0 up");
  REQUIRE(pump_until(
      *port, [&] { return has_event(events, BusEventKind::interface_up); }, frames, events));
  CHECK(port->state() == BusState::error_active);
  CHECK(port->send(frame(0x1)) == SendStatus::sent);
}

TEST_CASE("an interface that disappears and comes back is reopened") {
  auto port = open_bus();
  std::vector<ReceivedFrame> frames;
  std::vector<BusEvent> events;
  shell("ip link del vcan0");
  const bool gone = pump_until(
      *port, [&] { return has_event(events, BusEventKind::interface_gone); }, frames, events);
  shell("ip link add vcan0 type vcan && ip link set vcan0 up");
  REQUIRE(gone);
  CHECK(port->send(frame(0x1)) == SendStatus::bus_down);
  REQUIRE(pump_until(
      *port, [&] { return has_event(events, BusEventKind::reopened); }, frames, events));
  CHECK(port->stats().reopens == 1);
  shell("cansend vcan0 0300FD01#0000000000000000");
  frames.clear();
  REQUIRE(pump_until(
      *port, [&] { return !frames.empty(); }, frames, events));
  CHECK(frames[0].frame.id == 0x0300FD01);
}

namespace {

// Writes a controller error frame onto vcan0 from a raw socket of its own, the
// way a real controller's driver delivers them to every reader.
void inject_error_frame(canid_t error_class, std::uint8_t controller_status = 0) {
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  REQUIRE(fd >= 0);
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(if_nametoindex(kBus));
  REQUIRE(bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0);
  can_frame error{};
  error.can_id = CAN_ERR_FLAG | error_class;
  error.len = CAN_ERR_DLC;
  error.data[1] = controller_status;
  CHECK(write(fd, &error, sizeof(error)) == static_cast<ssize_t>(sizeof(error)));
  close(fd);
}

bool has_state(const std::vector<BusEvent>& events, BusState state) {
  return std::any_of(events.begin(), events.end(), [state](const BusEvent& e) {
    return e.kind == BusEventKind::state_changed && e.detail == static_cast<std::uint32_t>(state);
  });
}

}  // namespace

TEST_CASE("error frames on the bus: error-passive, bus-off and the restart reach the port as state changes") {
  auto port = open_bus();
  std::vector<ReceivedFrame> frames;
  std::vector<BusEvent> events;
  inject_error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE);
  REQUIRE(pump_until(
      *port, [&] { return has_state(events, BusState::error_passive); }, frames, events));
  CHECK(port->state() == BusState::error_passive);
  inject_error_frame(CAN_ERR_BUSOFF);
  REQUIRE(pump_until(
      *port, [&] { return has_state(events, BusState::bus_off); }, frames, events));
  CHECK(port->state() == BusState::bus_off);
  inject_error_frame(CAN_ERR_RESTARTED);
  REQUIRE(pump_until(
      *port, [&] { return has_event(events, BusEventKind::restarted); }, frames, events));
  CHECK(port->state() == BusState::error_active);
  CHECK(port->stats().error_frames == 3);
  CHECK(frames.empty());  // error frames are events, never data
}
