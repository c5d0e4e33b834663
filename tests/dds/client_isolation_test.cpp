// SPDX-License-Identifier: Apache-2.0
// No DDS participant can lock out, starve or hide from another: command
// sequences are kept per writer, requests are bounded per writer, and every
// safety-relevant request is recorded with who sent it.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "dds_rig.hpp"

using namespace robstride;
using core::AdminOp;
using core::ControlMode;
using ddsrig::eventually;

using ddsrig::configured;
using ddsrig::kOk;

namespace {

bool reaches(ddsrig::Client& client, float position, std::uint64_t& seq) {
  return ddsrig::reaches(client, "hip", "hip", position, seq);
}

}  // namespace

TEST_CASE("a client id taken by another writer with sequence 2^64-1 does not lock out the client") {
  ddsrig::Daemon daemon;
  ddsrig::Client victim(daemon.prefix, "sine_client-42");
  ddsrig::Client attacker(daemon.prefix, "sine_client-42");
  REQUIRE(victim.connected());
  REQUIRE(attacker.connected());
  REQUIRE(configured(victim, "hip"));
  REQUIRE(victim.ask(ddsrig::request(AdminOp::enable, "hip"))->status == kOk);
  std::uint64_t seq = 0;
  REQUIRE(reaches(victim, 0.2F, seq));

  const std::uint64_t before = daemon.bridge->stats().commands;
  attacker.send({}, std::numeric_limits<std::uint64_t>::max());
  REQUIRE(eventually([&] { return daemon.bridge->stats().commands > before; }));
  CHECK(reaches(victim, -0.3F, seq));
}

TEST_CASE("a writer whose sequence restarts is taken as a new count, and reported") {
  ddsrig::Daemon daemon;
  ddsrig::Client client(daemon.prefix, "restarting");
  REQUIRE(client.connected());
  REQUIRE(configured(client, "hip"));
  REQUIRE(client.ask(ddsrig::request(AdminOp::enable, "hip"))->status == kOk);
  std::uint64_t seq = 1000;
  REQUIRE(reaches(client, 0.25F, seq));
  seq = 0;
  CHECK(reaches(client, -0.25F, seq));
  CHECK(
      eventually([&] { return client.saw_event("sequence_restart", "client 'restarting': sequence restarted at 1"); }));
}

TEST_CASE("one writer's flood of requests is bounded per writer, and another client's disable gets through") {
  ddsrig::Daemon daemon;
  ddsrig::Client flooder(daemon.prefix, "flooder");
  ddsrig::Client operator_client(daemon.prefix, "operator");
  REQUIRE(flooder.connected());
  REQUIRE(operator_client.connected());
  // 26, and the operator's 5 below: within the daemon's request history (32), so every one is taken
  // and must be answered.
  for (std::uint64_t id = 1; id <= 26; ++id) {
    dds::msg::Request r = ddsrig::request(AdminOp::read_param, "knee");
    r.param = 0x701E;
    dds::set_text(r.client_id, flooder.client_id);
    r.request_id = id;
    REQUIRE(flooder.requests.write(r));
  }
  // The operator's own requests fill its per-writer limit too: its disable still goes.
  for (std::uint64_t id = 1000; id < 1004; ++id) {
    dds::msg::Request r = ddsrig::request(AdminOp::read_param, "knee");
    r.param = 0x701E;
    dds::set_text(r.client_id, operator_client.client_id);
    r.request_id = id;
    REQUIRE(operator_client.requests.write(r));
  }
  const auto disabled = operator_client.ask(ddsrig::request(AdminOp::disable, "hip"));
  REQUIRE(disabled);
  CHECK(disabled->status == kOk);
  std::size_t busy = 0;
  std::size_t answered = 0;
  CHECK(eventually([&] {
    flooder.replies.take([&](const dds::msg::Reply& reply) {
      if (std::string_view(reply.client_id) != "flooder" || reply.status == 4) {
        return;
      }
      ++answered;
      if (std::string_view(reply.message).find("the limit per writer") != std::string_view::npos) {
        ++busy;
      }
    });
    return answered == 26;
  }));
  CHECK(busy >= 1);
}

TEST_CASE("safety-relevant requests leave an audit trail naming the client and its writer") {
  ddsrig::Daemon daemon;
  ddsrig::Client client(daemon.prefix, "operator-7");
  REQUIRE(client.connected());
  auto write = ddsrig::request(AdminOp::write_param, "hip");
  dds::set_text(write.param_name, "loc_kp");
  write.value = 12;
  client.ask(write);
  client.ask(ddsrig::request(AdminOp::version, "hip"));
  CHECK(eventually(
      [&] { return client.saw_event("audit", "param set hip loc_kp=12 asked by client 'operator-7' (writer "); }));
  CHECK_FALSE(client.saw_event("audit", "version"));
}

TEST_CASE("two hundred store requests store once within the flash-wear guard's interval, and say when the next may") {
  auto hip = ddsrig::motor("hip", 1, protocol::Model::rs00);
  hip.store_min_interval_ms = 3'600'000;
  ddsrig::Daemon daemon({hip});
  ddsrig::Client client(daemon.prefix, "storer");
  REQUIRE(client.connected());
  auto store = ddsrig::request(AdminOp::write_param, "hip");
  dds::set_text(store.param_name, "loc_kp");
  store.value = 15;
  store.store = true;
  int stored = 0;
  int guarded = 0;
  for (int i = 0; i < 200; ++i) {
    const auto reply = client.ask(store);
    REQUIRE(reply);
    stored += reply->status == kOk ? 1 : 0;
    guarded += reply->message.find("busy: flash-wear guard, next store allowed in 3") != std::string::npos ? 1 : 0;
  }
  CHECK(stored == 1);
  CHECK(guarded == 199);
  CHECK(daemon.on_sim([](sim::SimBus& b) { return b.motor(1)->parameters().saves(); }) == 1);
  std::uint64_t stores_in_diagnostics = 0;
  CHECK(eventually([&] {
    client.diagnostics.take([&](const dds::msg::BusDiagnostics& d) {
      for (std::uint32_t m = 0; m < d.motors._length; ++m) {
        if (dds::text_of(d.motors._buffer[m].name) == "hip") {
          stores_in_diagnostics = d.motors._buffer[m].stores;
        }
      }
    });
    return stores_in_diagnostics == 1;
  }));
}

TEST_CASE("text longer than its IDL bound is cut with a mark, never overruns the field") {
  dds::msg::Event e{};
  dds::set_text(e.kind, "fits");
  CHECK(dds::text_of(e.kind) == "fits");
  const std::string long_kind(100, 'k');
  dds::set_text(e.kind, long_kind);
  CHECK(dds::text_of(e.kind).size() == sizeof e.kind - 1);
  CHECK(dds::text_of(e.kind).substr(sizeof e.kind - 4) == "...");
  const std::string exact(sizeof e.kind - 1, 'x');
  dds::set_text(e.kind, exact);
  CHECK(dds::text_of(e.kind) == exact);
}
