// SPDX-License-Identifier: Apache-2.0
// After start the bus thread allocates nothing: every allocation made while
// the counter is armed on this thread is counted, and the loop's steps, with
// frames flowing both ways, must leave the count at zero.
#include <catch2/catch.hpp>

// The replaced operators below pair malloc with free on purpose; GCC's check
// sees the standard new inlined at a call site and the free here, and objects.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

#include <cstdlib>
#include <new>

#include "robstride/core/bus_loop.hpp"
#include "robstride/sim/sim_bus.hpp"

namespace {
thread_local bool armed = false;
thread_local std::size_t allocations = 0;
}  // namespace

namespace {
void* counted_allocation(std::size_t size) noexcept {
  if (armed) {
    ++allocations;
  }
  return std::malloc(size == 0 ? 1 : size);  // NOLINT(cppcoreguidelines-no-malloc)
}
}  // namespace

// Every non-aligned form, so that no allocation escapes the count and every
// delete matches its new (AddressSanitizer checks that).
void* operator new(std::size_t size) {
  if (void* p = counted_allocation(size)) {
    return p;
  }
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  if (void* p = counted_allocation(size)) {
    return p;
  }
  throw std::bad_alloc();
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return counted_allocation(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return counted_allocation(size); }
void operator delete(void* p) noexcept { std::free(p); }                           // NOLINT
void operator delete[](void* p) noexcept { std::free(p); }                         // NOLINT
void operator delete(void* p, std::size_t) noexcept { std::free(p); }              // NOLINT
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }            // NOLINT
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }    // NOLINT
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }  // NOLINT

using namespace robstride;

namespace {

core::AdminRequest request(core::AdminOp op, std::uint8_t motor) {
  core::AdminRequest r;
  r.op = op;
  r.motor = motor;
  r.param = 0x701F;  // spd_kp (loc_kp is set by the configuration, so not writable)
  r.value = 5.0;
  r.verify = true;
  r.scan_first = 1;
  r.scan_last = 8;
  return r;
}

}  // namespace

TEST_CASE("the bus loop's steps allocate nothing: configuring, streaming, switching modes, admin operations") {
  ManualClock clock;
  sim::SimBus bus(sim::SimBusConfig{}, clock);
  core::BusSettings settings;
  settings.name = "leg";
  for (std::uint8_t id = 1; id <= 4; ++id) {
    core::MotorSettings m;
    m.name = "m" + std::to_string(id);
    m.id = id;
    m.spec = protocol::model_spec(protocol::Model::rs00);
    m.rate_hz = 500;  // 4 x 500 Hz: 64 % of the bus in the worst case
    m.limits = core::limits_from_ranges(m.spec.ranges);
    m.params = {{"loc_kp", 30.0}};
    settings.motors.push_back(m);
    bus.add_motor(sim::default_motor_config(protocol::Model::rs00, id));
  }
  auto port = bus.connect("daemon");
  core::BusLoop loop(settings, *port, 0);
  core::BusInbox inbox = loop.take_inbox();
  core::BusOutbox outbox = loop.take_outbox();

  std::size_t counted = 0;
  std::uint64_t steps = 0;
  std::size_t results = 0;
  for (std::int64_t now = 50'000; now <= 400'000'000; now += 50'000) {
    bus.run_until(now);
    // The producer side, outside the counted region, as another thread would.
    if (now == 100'000'000) {
      inbox.submit(request(core::AdminOp::enable, 0));
      inbox.submit(request(core::AdminOp::enable, 1));
      inbox.submit(request(core::AdminOp::write_param, 2));
      inbox.submit(request(core::AdminOp::read_param, 3));
      inbox.submit(request(core::AdminOp::version, 3));
      inbox.submit(request(core::AdminOp::scan, 0));
    }
    if (now % 10'000'000 == 0) {
      core::Setpoint s;
      s.mode = core::ControlMode::mit;
      s.position = 0.3F;
      s.kp = 10.0F;
      s.kd = 0.5F;
      s.sequence = static_cast<std::uint64_t>(now);
      inbox.post(0, s);
      core::Setpoint v;
      v.mode = core::ControlMode::velocity;
      v.velocity = 2.0F;
      v.sequence = static_cast<std::uint64_t>(now);
      inbox.post(1, v);
    }
    armed = true;
    allocations = 0;
    loop.step(now);
    armed = false;
    counted += allocations;
    ++steps;
    core::AdminResult r;
    while (outbox.take_result(r)) {
      results += r.status == core::AdminStatus::ok ? 1 : 0;
    }
  }
  REQUIRE(outbox.take_snapshot());
  const auto& stats = outbox.snapshot().stats;
  CHECK(stats.frames_sent >= 800U);
  CHECK(stats.scan_probes >= 8U);
  CHECK(loop.channel(0).status().lifecycle == core::Lifecycle::enabled);
  CHECK(loop.channel(1).status().lifecycle == core::Lifecycle::enabled);
  CHECK(loop.channel(1).status().run_mode == core::run_mode::velocity);
  CHECK(results == 4 + 6);  // four configurations, six requests
  CHECK(steps == 8000);
  CHECK(counted == 0);
}
