// SPDX-License-Identifier: Apache-2.0
// An operator's "Stop, then Reset" written back to back over DDS: every e-stop stops the moving
// motor, however soon its release follows.
#include <catch2/catch.hpp>

#include <atomic>

#include "dds_rig.hpp"
#include "robstride/dds/wire.hpp"

using namespace robstride;
using core::AdminOp;
using core::ControlMode;
using ddsrig::eventually;

namespace {

// Counts the knee's transitions out of enabled into estop; on the publisher thread.
class StopCounter final : public dds::BusObserver {
 public:
  void on_event(std::size_t, const core::BusMotorEvent& e) override {
    if (e.motor == 1 && e.event.from == core::Lifecycle::enabled && e.event.to == core::Lifecycle::estop) {
      stops_.fetch_add(1, std::memory_order_relaxed);
    }
  }
  void on_port_event(std::size_t, const can::BusEvent&) override {}
  void on_result(std::size_t, const core::AdminResult&) override {}
  void on_snapshot(std::size_t, const core::BusSnapshot&) override {}
  void on_refused(const std::string&) override {}
  void on_audit(const std::string&) override {}
  [[nodiscard]] int stops() const { return stops_.load(std::memory_order_relaxed); }

 private:
  std::atomic<int> stops_{0};
};

dds::msg::Request estop_request(ddsrig::Client& client, bool on) {
  dds::msg::Request r{};
  r.op = on ? dds::wire::kOpEstop : dds::wire::kOpEstopRelease;
  dds::set_text(r.client_id, client.client_id);
  r.request_id = ++client.last_request;
  return r;
}

}  // namespace

TEST_CASE("200 e-stop and release pairs written back to back while the motor moves: 200 stops") {
  StopCounter counter;
  ddsrig::Daemon daemon(
      {ddsrig::motor("hip", 1, protocol::Model::rs00), ddsrig::motor("knee", 2, protocol::Model::rs03)}, &counter);
  ddsrig::Client client(daemon.prefix);
  REQUIRE(client.connected());
  REQUIRE(ddsrig::configured(client, "knee"));
  constexpr int kPairs = 200;
  std::uint64_t sequence = 0;
  int ok_replies = 0;
  for (int pair = 0; pair < kPairs; ++pair) {
    REQUIRE(client.ask(ddsrig::request(AdminOp::enable, "knee"))->status == ddsrig::kOk);
    const std::uint64_t first = sequence + 1;
    REQUIRE(eventually([&] {
      auto s = ddsrig::setpoint("knee", ControlMode::mit);
      s.velocity = 2.0F;  // moving at 2 rad/s on damping alone
      s.kd = 1.0F;
      client.send({s}, ++sequence);
      const auto v = client.latest("knee");
      return v && v->lifecycle == ddsrig::kEnabled && v->applied_sequence >= first;
    }));
    const auto stop = estop_request(client, true);
    const auto release = estop_request(client, false);
    REQUIRE(client.requests.write(stop));
    REQUIRE(client.requests.write(release));
    int answered = 0;
    REQUIRE(eventually([&] {
      client.replies.take([&](const dds::msg::Reply& r) {
        if (client.client_id == r.client_id &&
            (r.request_id == stop.request_id || r.request_id == release.request_id)) {
          ++answered;
          ok_replies += r.status == ddsrig::kOk ? 1 : 0;
        }
      });
      return answered == 2;
    }));
    // Every stop answered ok has happened: the count catches up with the pairs sent.
    REQUIRE(eventually([&] { return counter.stops() == pair + 1; }));
  }
  CHECK(ok_replies == 2 * kPairs);
  CHECK(counter.stops() == kPairs);
  CHECK(eventually([&] { return !daemon.on_sim([](sim::SimBus& b) { return b.motor(2)->enabled(); }); }));
}
