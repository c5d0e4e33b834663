// SPDX-License-Identifier: Apache-2.0
// End to end through DDS: a client's setpoints and requests reach the
// simulated motors through robstrided's bridge, and state, replies, events
// and parameters come back. Everything asserted is a state or a count.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <mutex>
#include <set>
#include <thread>

#include "dds_rig.hpp"
#include "robstride/dds/wire.hpp"

using namespace robstride;
using core::AdminOp;
using core::ControlMode;
using ddsrig::eventually;

using ddsrig::configured;
using ddsrig::kEnabled;
using ddsrig::kOk;
using ddsrig::kRejected;

TEST_CASE("a setpoint goes in, the simulated motor moves, and the state comes out") {
  ddsrig::Daemon daemon;
  ddsrig::Client client(daemon.prefix);
  REQUIRE(client.connected());
  REQUIRE(configured(client, "hip"));
  const auto enabled = client.ask(ddsrig::request(AdminOp::enable, "hip"));
  REQUIRE(enabled);
  CHECK(enabled->status == kOk);
  std::uint64_t seq = 0;
  CHECK(ddsrig::reaches(client, "hip", "hip", 0.5F, seq, 0.02F));
  CHECK(daemon.on_sim([](sim::SimBus& b) { return b.motor(1)->enabled(); }));
  CHECK(std::fabs(daemon.on_sim([](sim::SimBus& b) { return b.motor(1)->position(); }) - 0.5) < 0.05);
}

TEST_CASE("state goes out when a cycle completes, at most state_rate_hz (a cap, not a clock)") {
  ddsrig::Daemon daemon;  // two motors at 200 Hz: 200 to 400 cycles a second; the cap is 100 Hz
  ddsrig::Client client(daemon.prefix);
  REQUIRE(client.connected());
  REQUIRE(configured(client, "hip"));
  const auto start = std::chrono::steady_clock::now();
  const std::uint64_t before = daemon.bridge->stats().state_samples;
  REQUIRE(eventually([&] { return daemon.bridge->stats().state_samples >= before + 50; }));
  const std::uint64_t after = daemon.bridge->stats().state_samples;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // A late publisher only publishes less; the bucket lets two through at once, and its credit
  // accrues 5 % faster than time (so that a delay once is caught up).
  CHECK(static_cast<double>(after - before) <= 105.0 * seconds + 2.0);
}

TEST_CASE("a state sample says when its newest reply came and when each motor's next frame is due") {
  ddsrig::Daemon daemon;
  ddsrig::Client client(daemon.prefix);
  REQUIRE(client.connected());
  REQUIRE(configured(client, "hip"));
  const std::int64_t period = static_cast<std::int64_t>(1e9 / daemon.settings.motors[0].rate_hz);
  REQUIRE(eventually([&] {
    const auto hip = client.latest("hip");
    return hip && hip->newest_feedback_ns > 0;
  }));
  const auto hip = client.latest("hip");
  CHECK(hip->newest_feedback_ns <= hip->sample_ns);
  // The next slot is after the step the sample is of, and no more than one period after it.
  CHECK(hip->next_slot_ns > hip->sample_ns);
  CHECK(hip->next_slot_ns <= hip->sample_ns + period);
}

TEST_CASE("diagnostics give the state's age at publication, from its newest reply to the write") {
  ddsrig::Daemon daemon;
  ddsrig::Client client(daemon.prefix);
  REQUIRE(client.connected());
  REQUIRE(configured(client, "hip"));
  dds::msg::BusDiagnostics seen{};
  REQUIRE(eventually([&] {
    client.diagnostics.take([&](const dds::msg::BusDiagnostics& d) {
      if (d.state_age_p50_ns > 0) {
        seen = d;
      }
    });
    return seen.state_age_p50_ns > 0;
  }));
  CHECK(seen.state_age_p50_ns <= seen.state_age_p99_ns);
  CHECK(seen.state_age_p99_ns <= seen.state_age_max_ns);
}

TEST_CASE("a full bus of 32 motors serves its last motor, and setpoints naming a 33rd are refused, not a crash") {
  std::vector<core::MotorSettings> motors;
  for (std::uint8_t id = 1; id <= core::kMaxMotorsPerBus; ++id) {
    motors.push_back(ddsrig::motor("m" + std::to_string(id), id, protocol::Model::rs00));
    motors.back().rate_hz = 50;
  }
  ddsrig::Daemon daemon(motors);
  ddsrig::Client client(daemon.prefix);
  REQUIRE(client.connected());
  // 32 start-up configurations run one after another: a minute is plenty even under a sanitizer.
  REQUIRE(configured(client, "m32", 60));
  std::uint64_t seq = 0;
  client.send({ddsrig::setpoint("m33", ControlMode::damp)}, ++seq);
  CHECK(eventually([&] { return client.saw_event("rejected_command", "unknown motor 'm33'"); }));
  client.send({ddsrig::setpoint("leg:33", ControlMode::damp)}, ++seq);
  CHECK(eventually([&] { return client.saw_event("rejected_command", "unknown motor 'leg:33'"); }));
  const auto enabled = client.ask(ddsrig::request(AdminOp::enable, "m32"));
  REQUIRE(enabled);
  CHECK(enabled->status == kOk);
  // The 32nd motor takes a setpoint addressed by BUS:ID (that it moves is the first test's; 32 sim
  // motors under a sanitizer are slow, so the bound is long).
  CHECK(eventually(
      [&] {
        auto sp = ddsrig::setpoint("leg:32", ControlMode::damp);
        client.send({sp}, ++seq);
        const auto v = client.latest("m32");
        return v && v->lifecycle == kEnabled && v->applied_sequence > 0;
      },
      60));
}

TEST_CASE("every admin operation answers over request/reply") {
  ddsrig::Daemon daemon;
  ddsrig::Client client(daemon.prefix);
  REQUIRE(client.connected());
  REQUIRE(configured(client, "hip"));
  REQUIRE(configured(client, "knee"));

  auto get = ddsrig::request(AdminOp::read_param, "knee");
  dds::set_text(get.param_name, "loc_kp");
  const auto got = client.ask(get);
  REQUIRE(got);
  CHECK(got->status == kOk);
  CHECK(got->value == Approx(60.0));
  CHECK(got->message == "param get knee: ok: loc_kp (0x701E) = 60");

  auto set = ddsrig::request(AdminOp::write_param, "leg:1");  // BUS:ID names a motor too
  set.param = 0x701E;
  set.value = 33.0;
  set.verify = true;
  set.store = true;
  CHECK(client.ask(set)->status == kOk);
  CHECK(daemon.on_sim([](sim::SimBus& b) { return b.motor(1)->parameters().flash_value(0x701E); }) == Approx(33.0));

  CHECK(client.ask(ddsrig::request(AdminOp::save, "knee"))->status == kOk);  // hip just stored: its guard waits
  CHECK(client.ask(ddsrig::request(AdminOp::zero, "hip"))->status == kOk);
  const auto version = client.ask(ddsrig::request(AdminOp::version, "knee"));
  CHECK(version->status == kOk);
  CHECK(version->version == daemon.on_sim([](sim::SimBus& b) { return b.motor(2)->config().version.parts; }));
  CHECK(client.ask(ddsrig::request(AdminOp::enable, "hip"))->status == kOk);
  CHECK(client.ask(ddsrig::request(AdminOp::disable, "hip"))->status == kOk);
  CHECK(client.ask(ddsrig::request(AdminOp::clear_fault, "hip"))->status == kOk);
  auto mode = ddsrig::request(AdminOp::set_mode, "hip");
  mode.mode = dds::wire::to_wire(ControlMode::velocity);
  CHECK(client.ask(mode)->status == kOk);
  CHECK(daemon.on_sim([](sim::SimBus& b) { return b.motor(1)->parameters().get(0x7005); }) == 2);

  auto scan = ddsrig::request(AdminOp::scan, "");
  dds::set_text(scan.bus, "leg");
  scan.scan_first = 1;
  scan.scan_last = 5;
  const auto found = client.ask(scan);
  REQUIRE(found);
  CHECK(found->status == kOk);
  CHECK(found->found_ids == std::vector<std::uint8_t>{1, 2});

  dds::msg::Request estop{};
  estop.op = dds::wire::kOpEstop;
  CHECK(client.ask(estop)->status == kOk);
  CHECK(eventually([&] {
    const auto v = client.latest("knee");
    return v && v->lifecycle == dds::wire::to_wire(core::Lifecycle::estop);
  }));
  CHECK(client.ask(ddsrig::request(AdminOp::enable, "knee"))->status == kRejected);
  estop.op = dds::wire::kOpEstopRelease;
  CHECK(client.ask(estop)->status == kOk);

  auto move = ddsrig::request(AdminOp::set_id, "knee");
  move.new_id = 9;
  CHECK(client.ask(move)->status == kOk);
  CHECK(daemon.on_sim([](sim::SimBus& b) { return b.motor(9) != nullptr; }));
  // The daemon follows it: the state says id 9, and leg:9 names knee.
  CHECK(eventually([&] {
    const auto v = client.latest("knee");
    return v && v->id == 9;
  }));
  auto back = ddsrig::request(AdminOp::set_id, "leg:9");
  back.new_id = 2;
  CHECK(client.ask(back)->status == kOk);
  CHECK(daemon.on_sim([](sim::SimBus& b) { return b.motor(2) != nullptr && b.motor(9) == nullptr; }));
}

TEST_CASE("a reply written before the daemon matched the asking reader still reaches it") {
  ddsrig::Daemon daemon;
  ddsrig::Client client(daemon.prefix);
  REQUIRE(client.connected());
  dds::msg::Request estop{};
  estop.op = dds::wire::kOpEstop;
  dds::set_text(estop.client_id, client.client_id);
  estop.request_id = 77;
  REQUIRE(client.requests.write(estop));
  REQUIRE(eventually([&] { return client.saw_event("estop", "e-stop set"); }));

  // This reader did not exist when the daemon answered: only the replies' durability can bring it.
  dds::Reader<dds::msg::Reply> late(client.participant, client.reply_topic, dds::Qos::with(dds::qos::reply));
  bool answered = false;
  CHECK(eventually([&] {
    late.take([&](const dds::msg::Reply& r) {
      answered = answered || (client.client_id == r.client_id && r.request_id == 77 && r.status == kOk);
    });
    return answered;
  }));
}

TEST_CASE("a late joiner gets every motor's known parameters at once") {
  ddsrig::Daemon daemon;
  {
    ddsrig::Client early(daemon.prefix);
    REQUIRE(early.connected());
    REQUIRE(configured(early, "hip"));
    REQUIRE(configured(early, "knee"));
  }
  ddsrig::Client late(daemon.prefix, "late");
  dds::Reader<dds::msg::Parameters> parameters(late.participant, late.parameters_topic,
                                               dds::Qos::with(dds::qos::parameters));
  std::map<std::string, double> can_timeout;
  CHECK(eventually([&] {
    parameters.take([&](const dds::msg::Parameters& p) {
      for (std::uint32_t m = 0; m < p.motors._length; ++m) {
        for (std::uint32_t k = 0; k < p.motors._buffer[m].values._length; ++k) {
          if (p.motors._buffer[m].values._buffer[k].index == 0x7028) {
            can_timeout[p.motors._buffer[m].motor] = p.motors._buffer[m].values._buffer[k].value;
          }
        }
      }
    });
    return can_timeout.size() == 2;
  }));
  CHECK(can_timeout["hip"] == 4000);  // 200 ms in 1/20000 s
}

TEST_CASE("bad input from clients is refused with a reason and stalls nothing") {
  ddsrig::Daemon daemon;
  ddsrig::Client client(daemon.prefix);
  REQUIRE(client.connected());
  REQUIRE(configured(client, "hip"));
  std::uint64_t seq = 100;

  auto nan = ddsrig::setpoint("hip", ControlMode::mit);
  nan.torque = std::numeric_limits<float>::quiet_NaN();
  client.send({nan}, ++seq);
  CHECK(eventually([&] { return client.saw_event("rejected_command", "torque is not a finite number"); }));

  client.send({ddsrig::setpoint("shoulder", ControlMode::damp)}, ++seq);
  CHECK(eventually([&] { return client.saw_event("rejected_command", "unknown motor 'shoulder'"); }));

  auto misfit = ddsrig::setpoint("hip", ControlMode::velocity);
  misfit.kp = 5.0F;
  client.send({misfit}, ++seq);
  CHECK(eventually([&] { return client.saw_event("rejected_command", "kp is not used in velocity mode"); }));

  auto bad_mode = ddsrig::setpoint("hip", ControlMode::damp);
  bad_mode.mode = 42;
  client.send({bad_mode}, ++seq);
  CHECK(eventually([&] { return client.saw_event("rejected_command", "mode 42 is not 0..5"); }));

  std::vector<dds::msg::MotorSetpoint> oversized(65, ddsrig::setpoint("hip", ControlMode::damp));
  CHECK_FALSE(client.send(oversized, ++seq));  // the bound of 64 is enforced on the way out

  dds::msg::Request unknown_op{};
  unknown_op.op = 77;
  const auto refused = client.ask(unknown_op);
  REQUIRE(refused);
  CHECK(refused->status == kRejected);
  CHECK(refused->message.find("unknown op 77") != std::string::npos);
  const auto nobody = client.ask(ddsrig::request(AdminOp::enable, "shoulder"));
  CHECK(nobody->status == kRejected);
  CHECK(nobody->message == "enable: unknown motor 'shoulder'; the daemon has: hip, knee");
  auto out_of_range = ddsrig::request(AdminOp::write_param, "hip");
  dds::set_text(out_of_range.param_name, "limit_spd");
  out_of_range.value = 1e6;
  const auto range = client.ask(out_of_range);
  CHECK(range->status == kRejected);
  CHECK(range->message.find("limit_spd (0x7017)") != std::string::npos);

  // A flood from three clients: ten thousand samples a second for half a second.
  std::vector<std::unique_ptr<ddsrig::Client>> flooders;
  for (int i = 0; i < 3; ++i) {
    flooders.push_back(std::make_unique<ddsrig::Client>(daemon.prefix, "flood" + std::to_string(i)));
    REQUIRE(flooders.back()->connected());
  }
  const auto commands_before = daemon.bridge->stats().commands;
  for (std::uint64_t n = 1; n <= 5000; ++n) {
    auto s = ddsrig::setpoint("hip", ControlMode::damp);
    flooders[n % 3]->send({s}, n);
    if (n % 100 == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  CHECK(eventually([&] { return daemon.bridge->stats().commands > commands_before + 100; }));
  // The daemon still answers, and state keeps coming.
  CHECK(client.ask(ddsrig::request(AdminOp::version, "hip"))->status == kOk);
  const auto samples = daemon.bridge->stats().state_samples;
  CHECK(eventually([&] { return daemon.bridge->stats().state_samples > samples + 10; }));
}

namespace {

// Counts calls per kind and the threads they came on: a daemon's observer (its log limiter)
// holds no lock, so every call must come from one thread.
class ThreadRecordingObserver : public dds::BusObserver {
 public:
  void on_event(std::size_t, const core::BusMotorEvent&) override { note(events); }
  void on_port_event(std::size_t, const can::BusEvent&) override { note(events); }
  void on_result(std::size_t, const core::AdminResult&) override { note(results); }
  void on_snapshot(std::size_t, const core::BusSnapshot&) override { note(snapshots); }
  void on_refused(const std::string&) override { note(refusals); }
  void on_audit(const std::string&) override { note(audits); }

  [[nodiscard]] std::size_t threads() {
    const std::lock_guard lock(mutex_);
    return threads_.size();
  }
  [[nodiscard]] bool saw_all() {
    const std::lock_guard lock(mutex_);
    return events > 0 && results > 0 && snapshots > 0 && refusals > 0 && audits > 0;
  }

 private:
  void note(std::uint64_t& count) {
    const std::lock_guard lock(mutex_);
    ++count;
    threads_.insert(std::this_thread::get_id());
  }
  std::uint64_t events = 0, results = 0, snapshots = 0, refusals = 0, audits = 0;
  std::mutex mutex_;
  std::set<std::thread::id> threads_;
};

}  // namespace

TEST_CASE("a current-mode setpoint for an MIT-protocol motor is refused with the reason, and nothing moves") {
  auto knee = ddsrig::motor("knee", 2, protocol::Model::rs03);
  knee.protocol = protocol::Protocol::mit;
  ddsrig::Daemon daemon({ddsrig::motor("hip", 1, protocol::Model::rs00), knee});
  ddsrig::Client client(daemon.prefix);
  REQUIRE(client.connected());
  REQUIRE(configured(client, "knee"));
  auto current = ddsrig::setpoint("knee", ControlMode::current);
  current.current = 3.0F;
  client.send({current}, 1);
  CHECK(eventually([&] {
    return client.saw_event("rejected_command", "current mode: knee speaks the MIT protocol, which has none");
  }));
  CHECK(daemon.on_sim([](sim::SimBus& b) { return b.motor(2)->parameters().get(protocol::param_index::run_mode); }) !=
        protocol::run_mode::current);
}

TEST_CASE("the observer hears refusals, audits, events, results and snapshots all on one thread") {
  ThreadRecordingObserver observer;
  {
    ddsrig::Daemon daemon({ddsrig::motor("hip", 1, protocol::Model::rs00)}, &observer);
    ddsrig::Client client(daemon.prefix);
    REQUIRE(client.connected());
    REQUIRE(configured(client, "hip"));
    client.send({ddsrig::setpoint("shoulder", ControlMode::damp)}, 1);          // refused on the intake thread
    CHECK(client.ask(ddsrig::request(AdminOp::enable, "hip"))->status == kOk);  // audited there too
    CHECK(client.ask(ddsrig::request(AdminOp::disable, "hip"))->status == kOk);
    CHECK(eventually([&] { return observer.saw_all(); }));
  }
  CHECK(observer.threads() == 1);
}

TEST_CASE("after a reload, a setpoint over DDS is clamped by the new limits, wider or narrower, not the old") {
  auto hip = ddsrig::motor("hip", 1, protocol::Model::rs00);
  hip.limits.position_max = 0.4F;
  ddsrig::Daemon daemon({hip});
  ddsrig::Client client(daemon.prefix);
  REQUIRE(client.connected());
  REQUIRE(configured(client, "hip"));
  REQUIRE(client.ask(ddsrig::request(AdminOp::enable, "hip"))->status == kOk);
  std::uint64_t seq = 0;
  const auto settles_at = [&](float commanded, float expected) {
    return eventually([&] {
      auto s = ddsrig::setpoint("hip", ControlMode::mit);
      s.position = commanded;
      s.kp = 20.0F;
      s.kd = 1.0F;
      client.send({s}, ++seq);
      const auto v = client.latest("hip");
      return v && v->lifecycle == kEnabled && std::fabs(v->position - expected) < 0.03F;
    });
  };
  const auto reload = [&](float position_max) {
    core::AdminRequest r;
    r.op = AdminOp::set_limits;
    r.motor = 0;
    r.limits = hip.limits;
    r.limits.position_max = position_max;
    r.command_timeout_ms = hip.command_timeout_ms;
    r.on_timeout = hip.on_timeout;
    r.damp_kd = hip.damp_kd;
    daemon.bridge->submit_own(0, r);
  };
  CHECK(settles_at(1.0F, 0.4F));
  reload(0.8F);
  CHECK(settles_at(1.0F, 0.8F));  // beyond the old limit, inside the new one
  reload(0.2F);
  CHECK(settles_at(0.6F, 0.2F));  // inside the old limit, beyond the new one
}

TEST_CASE("a bus event on the events topic says what it was: the new bus state") {
  ddsrig::Daemon daemon;
  ddsrig::Client client(daemon.prefix);
  REQUIRE(client.connected());
  daemon.bus.post([](sim::SimBus& b, std::int64_t) { b.bus_off(20'000'000); });
  CHECK(eventually([&] { return client.saw_event("bus", "state_changed: bus_off"); }));
  CHECK(eventually([&] { return client.saw_event("bus", "state_changed: error_active"); }));
}

TEST_CASE("a client that joins late gets every kept event, not only the last one") {
  ddsrig::Daemon daemon;
  {
    ddsrig::Client early(daemon.prefix);
    REQUIRE(early.connected());
    REQUIRE(configured(early, "hip"));
    REQUIRE(early.ask(ddsrig::request(AdminOp::enable, "hip")));
    REQUIRE(early.ask(ddsrig::request(AdminOp::disable, "hip")));
    REQUIRE(eventually([&] { return early.saw_event("disabled", ""); }));
  }
  ddsrig::Client late(daemon.prefix);
  REQUIRE(late.connected());
  CHECK(eventually([&] { return late.saw_event("enabled", ""); }));
  CHECK(eventually([&] { return late.saw_event("disabled", ""); }));
}

TEST_CASE("an enable and a disable written back to back end with the motor disabled") {
  // The intake holds ordinary requests for fairness but hands stops on at once: the order they
  // arrived in must still decide, or the enable would run after the disable.
  ddsrig::Daemon daemon;
  ddsrig::Client client(daemon.prefix);
  REQUIRE(client.connected());
  for (int round = 0; round < 5; ++round) {
    auto enable = ddsrig::request(AdminOp::enable, "knee");
    dds::set_text(enable.client_id, client.client_id);
    enable.request_id = 1000 + 2 * static_cast<std::uint64_t>(round);
    auto disable = ddsrig::request(AdminOp::disable, "knee");
    dds::set_text(disable.client_id, client.client_id);
    disable.request_id = enable.request_id + 1;
    REQUIRE(client.requests.write(enable));
    REQUIRE(client.requests.write(disable));
    int answered = 0;
    CHECK(eventually([&] {
      client.replies.take([&](const dds::msg::Reply& r) {
        answered += client.client_id == r.client_id &&
                    (r.request_id == enable.request_id || r.request_id == disable.request_id);
      });
      return answered == 2;
    }));
    CHECK(eventually([&] {
      const auto v = client.latest("knee");
      return v && v->lifecycle == dds::wire::to_wire(core::Lifecycle::disabled);
    }));
    CHECK_FALSE(daemon.on_sim([](sim::SimBus& b) { return b.motor(2)->enabled(); }));
  }
}

TEST_CASE("a start-up configuration that fails is a setup_failed event with why, and the motor stays unconfigured") {
  auto hip = ddsrig::motor("hip", 1, protocol::Model::rs00);
  hip.params = {{"mechPos", 1.0}};  // read-only: the write cannot verify
  ddsrig::Daemon daemon({hip});
  ddsrig::Client client(daemon.prefix);
  REQUIRE(client.connected());
  CHECK(eventually([&] {
    return client.saw_event("setup_failed", "configure hip: motor error: mechPos (0x7019) read back") &&
           client.saw_event("setup_failed", "not tried again until a clear-fault, an enable or a reload");
  }));
  REQUIRE(eventually([&] { return client.latest("hip").has_value(); }));
  CHECK_FALSE(client.latest("hip")->configured);
}
