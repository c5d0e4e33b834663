// SPDX-License-Identifier: Apache-2.0
// robstride-sim: simulated RobStride motors on a real SocketCAN interface, so
// the daemon, can-utils or any CAN program can talk to them as to hardware.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <array>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <memory>

#include "robstride/can/frame_text.hpp"
#include "robstride/can/socketcan_port.hpp"
#include "robstride/cli_docs/cli_docs.hpp"
#include "robstride/clock/clock.hpp"
#include "robstride/config/sim_setup.hpp"
#include "robstride/protocol/models.hpp"
#include "robstride/sim/pty_adapter_port.hpp"
#include "robstride/version.hpp"

namespace {

std::int64_t realtime_minus_monotonic_ns() {
  timespec real{};
  timespec mono{};
  clock_gettime(CLOCK_REALTIME, &real);
  clock_gettime(CLOCK_MONOTONIC, &mono);
  return (static_cast<std::int64_t>(real.tv_sec) - mono.tv_sec) * 1'000'000'000 + (real.tv_nsec - mono.tv_nsec);
}

// candump -L lines: "(seconds.micros) interface ID#DATA".
class FrameLog {
 public:
  FrameLog(const std::string& path, std::string interface)
      : file_(std::fopen(path.c_str(), "w")),
        interface_(std::move(interface)),
        offset_ns_(realtime_minus_monotonic_ns()) {}
  ~FrameLog() {
    if (file_ != nullptr) {
      static_cast<void>(std::fclose(file_));
    }
  }
  FrameLog(const FrameLog&) = delete;
  FrameLog& operator=(const FrameLog&) = delete;
  FrameLog(FrameLog&&) = delete;
  FrameLog& operator=(FrameLog&&) = delete;

  [[nodiscard]] bool ok() const { return file_ != nullptr; }

  void write(const robstride::protocol::CanFrame& frame, std::int64_t monotonic_ns) {
    const std::int64_t real = monotonic_ns + offset_ns_;
    fmt::print(file_, "({}.{:06}) {} {}\n", real / 1'000'000'000, (real % 1'000'000'000) / 1000, interface_,
               robstride::can::format_cansend(frame));
    static_cast<void>(std::fflush(file_));  // a log read while the sim runs
  }

 private:
  std::FILE* file_;
  std::string interface_;
  std::int64_t offset_ns_;
};

int run(int argc, char** argv) {
  CLI::App app{"robstride-sim: simulated RobStride motors on a SocketCAN interface"};
  std::string config_path = "config/sim-motors.yaml";
  std::string interface = "vcan0";
  std::string log_path;
  app.add_option("-c,--config", config_path,
                 "YAML file describing the motors (an example: /usr/share/robstrided/examples/sim-motors.yaml)");
  app.add_option("-i,--interface", interface, "SocketCAN interface to attach to");
  std::string serial_pty;
  app.add_option("--serial-pty", serial_pty,
                 "Instead of a CAN interface, serve the motors through a pseudo-terminal linked at this path, speaking "
                 "RobStride's USB-CAN adapter framing (robstrided: interface: serial:PATH)")
      ->excludes("--interface");
  double serial_noise = 0;
  app.add_option("--serial-noise", serial_noise,
                 "--serial-pty: with this probability a frame to the host has garbage bytes before it (now and then "
                 "a false \"AT\") and comes in two writes: line noise and a replug's leftovers")
      ->check(CLI::Range(0.0, 1.0))
      ->needs("--serial-pty");
  app.add_option("--log", log_path, "Write every frame on the bus to FILE in candump -L format");
  app.set_version_flag("--version", std::string(robstride::kVersion));
  static constexpr std::array<robstride::cli_docs::ManPageEntry, 1> kManPageFiles{
      {{"/usr/share/robstrided/examples/sim-motors.yaml", "Four motors of different models, to copy from."}}};
  static constexpr std::array<robstride::cli_docs::ManPageEntry, 2> kManPageExamples{
      {{"ip link add vcan0 type vcan && ip link set vcan0 up", "Make a virtual CAN interface (as root)."},
       {"robstride-sim --interface vcan0 --config /usr/share/robstrided/examples/sim-motors.yaml --log sim.log",
        "Simulate its motors on vcan0 and keep every frame in sim.log; candump vcan0 shows them too."}}};
  static const robstride::cli_docs::ManPageText kManPage{
      "simulated RobStride motors on a SocketCAN interface",
      "Answers every RobStride frame type as the motors of its configuration would, with their "
      "timing and firmware quirks, on a CAN interface (vcan0 for tests): robstrided, robstridectl "
      "--direct and can-utils see real frames. Ctrl-C ends it.",
      kManPageFiles, kManPageExamples, "robstrided(8), robstridectl(1), candump(1), cansend(1)"};
  robstride::cli_docs::add_man_page_flag(app, "robstride-sim", 1, robstride::kVersion, kManPage);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help and --version are not errors; usage errors exit 2
  }

  robstride::config::SimSetup setup;
  try {
    setup = robstride::config::load_sim_setup(config_path);
  } catch (const robstride::config::ConfigError& e) {
    std::cerr << "robstride-sim: " << e.what() << '\n';
    return 2;
  }
  std::unique_ptr<robstride::can::Port> port;
  if (!serial_pty.empty()) {
    try {
      port = std::make_unique<robstride::sim::PtyAdapterPort>(serial_pty, robstride::sim::LineNoise{serial_noise, 1});
    } catch (const std::runtime_error& e) {
      std::cerr << "robstride-sim: --serial-pty " << serial_pty << ": " << e.what() << '\n';
      return 1;
    }
    interface = "serial:" + serial_pty;
  } else {
    auto socketcan = robstride::can::SocketCanPort::open(interface, {});
    if (!socketcan.ok()) {
      std::cerr << "robstride-sim: " << socketcan.error().message << '\n';
      return 1;
    }
    port = std::move(socketcan).value();
  }
  std::unique_ptr<FrameLog> log;
  if (!log_path.empty()) {
    log = std::make_unique<FrameLog>(log_path, interface);
    if (!log->ok()) {
      std::cerr << "robstride-sim: cannot write the frame log '" << log_path << "'\n";
      return 1;
    }
  }

  // Block the stop signals before any thread starts, then wait for one.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  const robstride::MonotonicClock clock;
  setup.bus.name = interface;
  robstride::sim::SimBus bus(setup.bus, clock);
  robstride::config::add_motors(bus, setup);
  bus.attach(*port);
  if (log) {
    bus.set_frame_observer([&log](const robstride::protocol::CanFrame& f, std::int64_t t) { log->write(f, t); });
  }
  robstride::config::schedule_faults(bus, setup.faults, clock.now_ns());
  bus.start();
  std::string summary;
  for (const auto& motor : setup.motors) {
    summary += fmt::format("{}{} ({})", summary.empty() ? "" : ", ", motor.id,
                           robstride::protocol::model_name(motor.spec.model));
  }
  std::cout << fmt::format("robstride-sim: {} motor(s) on {}: {}; stop with Ctrl-C", setup.motors.size(), interface,
                           summary)
            << std::endl;

  int signal_number = 0;
  sigwait(&stop_signals, &signal_number);
  bus.stop();
  const auto stats = bus.stats();
  std::cout << fmt::format("robstride-sim: stopped by signal {}; {} frames on the wire", signal_number,
                           stats.frames_on_wire)
            << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "robstride-sim: " << e.what() << '\n';
    return 1;
  }
}
