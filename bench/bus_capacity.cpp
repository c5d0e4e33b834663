// SPDX-License-Identifier: Apache-2.0
// The bus-capacity search: for a number of motors, the highest rate at which a
// robstrided bus loop keeps every motor answered on a simulated 1 Mbit/s wire
// (no reply missed, no frame refused by a full transmit queue), on simulated
// time so the machine's own noise does not enter. The theoretical limit comes
// from the frames' own bit lengths: bitrate ÷ wire bits per motor-cycle (one
// command and its reply). One JSON line per motor count. --protocol mit runs the motors on the
// MIT protocol, whose 11-bit frames are shorter.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "robstride/clock/clock.hpp"
#include "robstride/core/bus_loop.hpp"
#include "robstride/core/limits.hpp"
#include "robstride/sim/sim_bus.hpp"

namespace {

using namespace robstride;

constexpr std::int64_t kStepNs = 10'000;
constexpr std::int64_t kEnableWithinNs = 30'000'000'000;  // configuration and enable, one motor at a time
constexpr std::int64_t kSettleNs = 500'000'000;
constexpr std::int64_t kMeasureNs = 1'500'000'000;

struct Outcome {
  bool sustained = false;
  double bits_per_cycle = 0;
};

// Runs `motors` MIT motors at `rate_hz` and says whether every cycle of the
// measured window was answered.
Outcome try_rate(int motors, double rate_hz, std::uint32_t bitrate, protocol::Protocol spoken) {
  core::BusSettings bus_settings;
  bus_settings.name = "capacity";
  bus_settings.bitrate = bitrate;
  bus_settings.max_load = 1.0;
  ManualClock clock;
  sim::SimBusConfig wire;
  wire.bitrate = bitrate;
  sim::SimBus bus(wire, clock);
  for (int i = 1; i <= motors; ++i) {
    core::MotorSettings m;
    m.name = fmt::format("m{}", i);
    m.id = static_cast<std::uint8_t>(i);
    m.spec = protocol::model_spec(protocol::Model::rs00);
    m.rate_hz = rate_hz;
    m.limits = core::limits_from_ranges(m.spec.ranges);
    m.command_timeout_ms = 60'000;
    m.enable_on_start = true;
    m.protocol = spoken;
    bus_settings.motors.push_back(m);
    sim::MotorConfig config = sim::default_motor_config(m.spec.model, m.id);
    config.quirks.announce_at_boot = false;
    config.protocol = spoken;
    bus.add_motor(config);
  }
  auto port = bus.connect("daemon");
  std::int64_t now = 0;
  core::BusLoop loop(bus_settings, *port, now);
  core::BusInbox inbox = loop.take_inbox();
  core::BusOutbox outbox = loop.take_outbox();
  core::Setpoint hold;
  hold.mode = core::ControlMode::mit;
  hold.kp = 5.0F;
  hold.kd = 0.5F;
  hold.sequence = 1;
  for (int i = 0; i < motors; ++i) {
    inbox.post(static_cast<std::size_t>(i), hold);
  }
  const auto run_to = [&](std::int64_t end) {
    while (now < end) {
      now += kStepNs;
      bus.run_until(now);
      loop.step(now);
      core::AdminResult ignored_result;
      while (outbox.take_result(ignored_result)) {
      }
      core::BusMotorEvent ignored_event;
      while (outbox.take_event(ignored_event)) {
      }
    }
  };
  const auto all_enabled_now = [&] {
    for (int i = 0; i < motors; ++i) {
      if (loop.channel(static_cast<std::size_t>(i)).status().lifecycle != core::Lifecycle::enabled) {
        return false;
      }
    }
    return true;
  };
  while (!all_enabled_now() && now < kEnableWithinNs) {
    run_to(now + 10'000'000);
  }
  const std::int64_t start = now + kSettleNs;
  run_to(start);
  std::uint64_t missed_before = 0;
  for (int i = 0; i < motors; ++i) {
    missed_before += loop.channel(static_cast<std::size_t>(i)).status().missed_replies;
  }
  const sim::SimBusStats before = bus.stats();
  run_to(start + kMeasureNs);
  const sim::SimBusStats after = bus.stats();
  std::uint64_t missed = 0;
  bool all_enabled = true;
  for (int i = 0; i < motors; ++i) {
    const auto& s = loop.channel(static_cast<std::size_t>(i)).status();
    missed += s.missed_replies;
    all_enabled = all_enabled && s.lifecycle == core::Lifecycle::enabled;
  }
  missed -= missed_before;
  const auto frames = static_cast<double>(after.frames_on_wire - before.frames_on_wire);
  const auto busy_bits = static_cast<double>(after.busy_ns - before.busy_ns) * 1e-9 * bitrate;
  Outcome out;
  out.sustained = all_enabled && missed == 0 && after.tx_overflow == before.tx_overflow;
  out.bits_per_cycle = frames > 0 ? 2.0 * busy_bits / frames : 0;
  return out;
}

int run(int argc, char** argv) {
  CLI::App app{"bus_capacity: the highest rate a bus loop sustains per motor count, vs the wire's limit"};
  std::vector<int> motor_counts{2, 4, 8};
  std::uint32_t bitrate = 1'000'000;
  app.add_option("--motors", motor_counts, "Motor counts to search")->delimiter(',');
  app.add_option("--bitrate", bitrate, "Bit rate of the simulated wire");
  std::string protocol_name = "private";
  app.add_option("--protocol", protocol_name, "The motors' protocol: private (29-bit frames) or mit (11-bit)")
      ->check(CLI::IsMember({"private", "mit"}));
  CLI11_PARSE(app, argc, argv);
  const protocol::Protocol spoken = protocol_name == "mit" ? protocol::Protocol::mit : protocol::Protocol::private_can;
  for (const int motors : motor_counts) {
    // The highest sustained rate, to 5 Hz, by bisection over 10..2000 Hz.
    double low = 10;
    double high = 2000;
    Outcome at_low = try_rate(motors, low, bitrate, spoken);
    if (!at_low.sustained) {
      low = 0;
      high = 0;
    } else if (Outcome at_high = try_rate(motors, high, bitrate, spoken); at_high.sustained) {
      low = high;
      at_low = at_high;
    }
    while (high - low > 5) {
      const double mid = std::round((low + high) / 2);
      const Outcome o = try_rate(motors, mid, bitrate, spoken);
      if (o.sustained) {
        low = mid;
        at_low = o;
      } else {
        high = mid;
      }
    }
    const double theoretical = at_low.bits_per_cycle > 0 ? bitrate / at_low.bits_per_cycle : 0;
    const nlohmann::json line = {{"motors", motors},
                                 {"protocol", protocol_name},
                                 {"max_rate_hz", low},
                                 {"sustained_cycles_per_s", motors * low},
                                 {"bits_per_cycle", at_low.bits_per_cycle},
                                 {"theoretical_cycles_per_s", theoretical},
                                 {"rate_capped", low >= 2000}};
    fmt::print("{}\n", line.dump());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "bus_capacity: {}\n", e.what());
    return 1;
  }
}
