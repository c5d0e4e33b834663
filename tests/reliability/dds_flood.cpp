// SPDX-License-Identifier: Apache-2.0
// A DDS flood against a running robstrided: N clients (each its own
// participant) stream setpoints to one motor each as fast as asked, while an
// operator client keeps asking for a parameter. Every request must be
// answered (a timeout reply is an answer; none may go missing). Then each
// client sends one last setpoint, which must be the one its motor applies;
// an e-stop must take every motor. Prints what it sent and what was lost;
// exits 1 if anything was.
//
//   dds_flood --prefix rt/robstride/ --motors shoulder,elbow,wrist --rate 3334 --seconds 3
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "robstride/client/daemon_client.hpp"
#include "robstride/core/admin.hpp"
#include "robstride/dds/wire.hpp"

namespace {

using namespace robstride;
using robstride::client::DaemonClient;
using Clock = std::chrono::steady_clock;

struct Flooder {
  std::string motor;
  std::unique_ptr<DaemonClient> client;
  std::uint64_t sends = 0;  // the client's sequence number counts every one
  std::uint64_t write_failures = 0;
};

dds::msg::MotorSetpoint hold_near_zero(const std::string& motor, double t) {
  dds::msg::MotorSetpoint s{};
  dds::set_text(s.motor, motor);
  s.mode = 0;  // mit
  s.position = static_cast<float>(0.05 * std::sin(t));
  s.kp = 5.0F;
  s.kd = 0.5F;
  return s;
}

dds::msg::Request request_for(std::uint8_t op, const std::string& motor) {
  dds::msg::Request r{};
  r.op = op;
  dds::set_text(r.motor, motor);
  return r;
}

bool ok(const std::optional<robstride::client::ReplyView>& reply) { return reply && reply->ok(); }

// Waits until every motor in the state satisfies `done` (up to 3 s).
bool wait_for_state(DaemonClient& operator_client, const std::function<bool(const robstride::client::MotorView&)>& done,
                    const std::vector<Flooder>& flooders) {
  const auto end = Clock::now() + std::chrono::seconds(3);
  while (Clock::now() < end) {
    std::size_t satisfied = 0;
    for (const auto& bus : operator_client.buses()) {
      for (const auto& m : bus.motors) {
        for (const auto& f : flooders) {
          satisfied += f.motor == m.name && done(m) ? 1U : 0U;
        }
      }
    }
    if (satisfied == flooders.size()) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

int run(int argc, char** argv) {
  CLI::App app{"dds_flood: setpoint flood from several DDS clients against robstrided, with an operator asking"};
  std::string prefix = "rt/robstride/";
  std::vector<std::string> motors;
  double rate = 10000;
  double seconds = 3;
  app.add_option("--prefix", prefix, "Topic prefix of the daemon")->capture_default_str();
  app.add_option("--motors", motors, "One client per motor (MIT mode)")->required()->delimiter(',');
  app.add_option("--rate", rate, "Commands per second per client")->capture_default_str()->check(CLI::Range(1.0, 1e5));
  app.add_option("--seconds", seconds, "How long to flood")->capture_default_str()->check(CLI::Range(0.1, 3600.0));
  CLI11_PARSE(app, argc, argv);

  DaemonClient operator_client(0, prefix, 5.0);
  std::vector<Flooder> flooders;
  flooders.reserve(motors.size());
  std::vector<std::thread> threads;
  threads.reserve(motors.size());
  for (const auto& motor : motors) {
    if (!ok(operator_client.ask(request_for(dds::wire::to_wire(core::AdminOp::enable), motor)))) {
      fmt::print(stderr, "dds_flood: could not enable {}\n", motor);
      return 1;
    }
  }
  for (const auto& motor : motors) {
    flooders.push_back(Flooder{motor, std::make_unique<DaemonClient>(0, prefix, 5.0)});
  }

  std::atomic<bool> flooding{true};
  const auto start = Clock::now();
  for (auto& f : flooders) {
    threads.emplace_back([&f, &flooding, rate, start] {
      const auto period = std::chrono::duration<double>(1.0 / rate);
      auto next = start;
      while (flooding.load(std::memory_order_relaxed)) {
        const double t = std::chrono::duration<double>(Clock::now() - start).count();
        ++f.sends;
        f.write_failures += f.client->send(hold_near_zero(f.motor, t)) ? 0U : 1U;
        next += std::chrono::duration_cast<Clock::duration>(period);
        std::this_thread::sleep_until(next);
      }
    });
  }
  std::uint64_t asked = 0;
  std::uint64_t answered = 0;
  std::uint64_t answered_ok = 0;
  std::uint64_t state_samples = 0;
  while (Clock::now() - start < std::chrono::duration<double>(seconds)) {
    auto read = request_for(dds::wire::to_wire(core::AdminOp::read_param), motors[asked % motors.size()]);
    read.param = 0x7017;  // limit_spd
    ++asked;
    const auto reply = operator_client.ask(read);
    answered += reply ? 1U : 0U;
    answered_ok += ok(reply) ? 1U : 0U;
    state_samples += operator_client.take_state([](const robstride::client::BusView&) {});
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  flooding = false;
  for (auto& t : threads) {
    t.join();
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();

  // The newest setpoint of each client must be the one its motor applies.
  for (auto& f : flooders) {
    ++f.sends;
    f.write_failures += f.client->send(hold_near_zero(f.motor, elapsed)) ? 0U : 1U;
  }
  const bool newest_applied = wait_for_state(
      operator_client,
      [&](const robstride::client::MotorView& m) {
        for (const auto& f : flooders) {
          if (f.motor == m.name) {
            return m.applied_sequence == f.sends;
          }
        }
        return false;
      },
      flooders);
  const bool estop_answered = ok(operator_client.ask(request_for(dds::wire::kOpEstop, "")));
  const bool estop_seen = wait_for_state(
      operator_client,
      [](const robstride::client::MotorView& m) { return robstride::client::lifecycle_name(m.lifecycle) == "estop"; },
      flooders);
  const bool released = ok(operator_client.ask(request_for(dds::wire::kOpEstopRelease, "")));

  std::uint64_t total = 0;
  for (const auto& f : flooders) {
    total += f.sends;
    fmt::print("client for {}: {} commands ({:.0f}/s), {} writes refused by DDS\n", f.motor, f.sends,
               static_cast<double>(f.sends) / elapsed, f.write_failures);
  }
  fmt::print("injected: {} commands from {} clients in {:.1f} s ({:.0f}/s in all)\n", total, flooders.size(), elapsed,
             static_cast<double>(total) / elapsed);
  fmt::print("operator: {} of {} parameter reads answered during the flood ({} ok); {} state samples received\n",
             answered, asked, answered_ok, state_samples);
  fmt::print(
      "after the flood: newest setpoint applied on every motor: {}; e-stop answered {}, seen on every motor {}, "
      "released {}\n",
      newest_applied ? "yes" : "NO", estop_answered ? "yes" : "NO", estop_seen ? "yes" : "NO", released ? "yes" : "NO");
  const bool lost_nothing =
      answered == asked && newest_applied && estop_answered && estop_seen && released && state_samples > 0;
  fmt::print("lost: {}\n", lost_nothing ? "nothing" : "see above");
  return lost_nothing ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "dds_flood: {}\n", e.what());
    return 1;
  }
}
