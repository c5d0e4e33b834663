// SPDX-License-Identifier: Apache-2.0
#include "busload_command.hpp"

#include <fmt/format.h>
#include <poll.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <nlohmann/json.hpp>
#include <ostream>

#include "client_types.hpp"
#include "exit_codes.hpp"
#include "robstride/can/frame_bits.hpp"
#include "robstride/can/open_port.hpp"

namespace robstridectl {

namespace {

constexpr auto kWindow = std::chrono::milliseconds(100);

}  // namespace

int run_busload(const BusloadOptions& o, std::ostream& out, std::ostream& err) {
  using Clock = std::chrono::steady_clock;
  const auto port = robstride::can::open_port(o.interface, {});
  if (!port.ok()) {
    err << "robstridectl busload: " << port.error().message << '\n';
    return kExitMotorError;
  }
  robstride::can::Port& can = *port.value();
  std::array<robstride::can::ReceivedFrame, 64> batch{};
  std::uint64_t frames = 0;
  std::uint64_t bits = 0;
  std::uint64_t window_bits = 0;
  std::uint64_t peak_window_bits = 0;
  const auto start = Clock::now();
  const auto end = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.duration_s));
  auto window_end = start + kWindow;
  while (Clock::now() < end) {
    pollfd fd{can.wait_fd(), POLLIN, 0};
    static_cast<void>(poll(&fd, 1, 10));
    for (std::size_t n = can.receive(batch); n > 0; n = can.receive(batch)) {
      for (std::size_t i = 0; i < n; ++i) {
        const unsigned b = robstride::can::frame_bits(batch[i].frame);
        bits += b;
        window_bits += b;
        ++frames;
      }
    }
    if (Clock::now() >= window_end) {
      peak_window_bits = std::max(peak_window_bits, window_bits);
      window_bits = 0;
      window_end += kWindow;
    }
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const double load = static_cast<double>(bits) / (seconds * o.bitrate);
  const double peak =
      static_cast<double>(peak_window_bits) / (std::chrono::duration<double>(kWindow).count() * o.bitrate);
  if (o.json) {
    out << nlohmann::json{{"interface", o.interface}, {"seconds", seconds}, {"frames", frames},       {"bits", bits},
                          {"bitrate", o.bitrate},     {"load", load},       {"peak_100ms_load", peak}}
               .dump()
        << '\n';
    return kExitOk;
  }
  out << fmt::format(
      "{}: {} frames, {} bits in {:.2f} s: load {:.1f} % of {} bit/s, busiest 100 ms {:.1f} % (listened only; "
      "bits counted with the stuff bits each frame really has)\n",
      o.interface, frames, bits, seconds, load * 100.0, o.bitrate, peak * 100.0);
  return kExitOk;
}

}  // namespace robstridectl
