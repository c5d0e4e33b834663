// SPDX-License-Identifier: Apache-2.0
// The sim rig's scenarios as frame traces: every frame on the bus, every motor event and every
// admin result, compared line for line with the traces in tests/core/golden. They pin the control
// core's behaviour while its insides are rebuilt; a change on purpose is recorded again with
// ROBSTRIDE_UPDATE_GOLDEN=1 and named in its commit.
#include <catch2/catch.hpp>

#include <functional>
#include <string>
#include <vector>

#include "frame_trace.hpp"
#include "robstride/protocol/firmware.hpp"
#include "sim_rig.hpp"

using namespace robstride;
using core::AdminOp;
using core::AdminStatus;
using rig::kMs;

namespace param = protocol::param_index;

namespace {

struct Scenario {
  std::string name;
  std::function<void(rig::Rig&, rig::FrameTrace&)> run;
  std::function<void(core::MotorSettings&)> tweak_knee;
};

void enable_both(rig::Rig& rig, rig::FrameTrace& trace) {
  trace.mark("enable hip and knee");
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  REQUIRE(rig.simple(AdminOp::enable, 1)->status == AdminStatus::ok);
}

// Streams MIT setpoints to the knee every 2 ms for `ms`, a slow ramp from `from`.
void stream_knee(rig::Rig& rig, std::uint64_t& sequence, int ms, float from) {
  for (int t = 0; t < ms; t += 2) {
    rig.setpoint(1, rig::mit(from + 0.002F * static_cast<float>(t), 20, 1, ++sequence));
    rig.run(2 * kMs);
  }
}

std::vector<Scenario> scenarios() {
  return {
      {"start_up",
       [](rig::Rig& rig, rig::FrameTrace& trace) {
         trace.mark("run 30 ms configured");
         rig.run(30 * kMs);
       },
       {}},
      {"mit_stream_then_disable",
       [](rig::Rig& rig, rig::FrameTrace& trace) {
         enable_both(rig, trace);
         std::uint64_t sequence = 0;
         trace.mark("stream the knee 100 ms");
         stream_knee(rig, sequence, 100, 0);
         trace.mark("disable both");
         REQUIRE(rig.simple(AdminOp::disable, 0)->status == AdminStatus::ok);
         REQUIRE(rig.simple(AdminOp::disable, 1)->status == AdminStatus::ok);
         rig.run(10 * kMs);
       },
       {}},
      {"command_timeout_hold_and_resume",
       [](rig::Rig& rig, rig::FrameTrace& trace) {
         enable_both(rig, trace);
         std::uint64_t sequence = 0;
         stream_knee(rig, sequence, 20, 0);
         trace.mark("stop streaming: the 20 ms command timeout holds");
         rig.run(60 * kMs);
         trace.mark("stream again: resumes");
         stream_knee(rig, sequence, 20, 0.04F);
       },
       [](core::MotorSettings& knee) { knee.on_timeout = core::TimeoutAction::hold; }},
      {"mode_switch_position_velocity_mit",
       [](rig::Rig& rig, rig::FrameTrace& trace) {
         core::AdminRequest to_position;
         to_position.op = AdminOp::set_mode;
         to_position.motor = 1;
         to_position.mode = core::ControlMode::position;
         trace.mark("set_mode position on the disabled knee");
         REQUIRE(rig.request(to_position)->status == AdminStatus::ok);
         REQUIRE(rig.simple(AdminOp::enable, 1)->status == AdminStatus::ok);
         std::uint64_t sequence = 0;
         for (int t = 0; t < 40; t += 2) {
           rig.setpoint(1, rig::position(0.001F * static_cast<float>(t), ++sequence));
           rig.run(2 * kMs);
         }
         trace.mark("a velocity setpoint switches through stop");
         for (int t = 0; t < 60; t += 2) {
           rig.setpoint(1, rig::velocity(0.5F, ++sequence));
           rig.run(2 * kMs);
         }
         trace.mark("an MIT setpoint switches back");
         stream_knee(rig, sequence, 60, 0);
       },
       {}},
      {"fault_and_clear",
       [](rig::Rig& rig, rig::FrameTrace& trace) {
         enable_both(rig, trace);
         std::uint64_t sequence = 0;
         stream_knee(rig, sequence, 20, 0);
         trace.mark("the hip's encoder fails");
         rig.bus.post([](sim::SimBus& b, std::int64_t t) { b.motor(1)->inject_fault(sim::InjectedFault::encoder, t); });
         stream_knee(rig, sequence, 20, 0.04F);
         trace.mark("clear the hip's fault");
         rig.simple(AdminOp::clear_fault, 0);
         rig.run(20 * kMs);
       },
       {}},
      {"estop_release_enable",
       [](rig::Rig& rig, rig::FrameTrace& trace) {
         enable_both(rig, trace);
         std::uint64_t sequence = 0;
         stream_knee(rig, sequence, 20, 0);
         trace.mark("e-stop");
         rig.inbox->request_estop(true);
         stream_knee(rig, sequence, 20, 0.04F);
         trace.mark("release, then enable the knee");
         rig.inbox->request_estop(false);
         rig.run(4 * kMs);
         REQUIRE(rig.simple(AdminOp::enable, 1)->status == AdminStatus::ok);
         stream_knee(rig, sequence, 20, 0.08F);
       },
       {}},
      {"position_limit_push_and_hold",
       [](rig::Rig& rig, rig::FrameTrace& trace) {
         enable_both(rig, trace);
         std::uint64_t sequence = 0;
         trace.mark("push the knee outward with torque, every field inside its limits");
         for (int t = 0; t < 200; t += 2) {
           core::Setpoint push = rig::mit(0.0F, 0, 0, ++sequence);
           push.velocity = 8.0F;
           push.torque = 30.0F;
           rig.setpoint(1, push);
           rig.run(2 * kMs);
         }
         trace.mark("stop pushing: the timeout and the pull bring it back");
         rig.run(200 * kMs);
       },
       [](core::MotorSettings& knee) {
         knee.limits.position_min = -0.3F;
         knee.limits.position_max = 0.3F;
         knee.limits.velocity = 8.0F;
         knee.limits.torque = 30.0F;
         knee.command_timeout_ms = 100;
       }},
      {"enabled_past_a_limit_is_pulled_back",
       [](rig::Rig& rig, rig::FrameTrace& trace) {
         trace.mark("enable the knee 0.8 rad below its range, a client asking for damping");
         REQUIRE(rig.simple(AdminOp::enable, 1)->status == AdminStatus::ok);
         std::uint64_t sequence = 0;
         for (int t = 0; t < 600; t += 10) {
           rig.setpoint(1, rig::mit(0, 0, 1, ++sequence));
           rig.run(10 * kMs);
         }
       },
       [](core::MotorSettings& knee) {
         knee.limits.position_min = 0.8F;  // the sim's joint starts at 0
         knee.limits.position_max = 1.2F;
         knee.command_timeout_ms = 100;
       }},
      {"offline_and_back",
       [](rig::Rig& rig, rig::FrameTrace& trace) {
         enable_both(rig, trace);
         trace.mark("the knee goes silent for 100 ms");
         rig.bus.motor(2)->set_silent(true);
         rig.run(100 * kMs);
         rig.bus.motor(2)->set_silent(false);
         trace.mark("the knee answers again and is configured again");
         REQUIRE(rig.ready());
         rig.run(20 * kMs);
       },
       {}},
      {"parameter_write_read_zero",
       [](rig::Rig& rig, rig::FrameTrace& trace) {
         core::AdminRequest write;
         write.op = AdminOp::write_param;
         write.motor = 1;
         write.param = param::loc_kp;
         write.value = 25;
         write.verify = true;
         trace.mark("write loc_kp 25 with verify");
         REQUIRE(rig.request(write)->status == AdminStatus::ok);
         core::AdminRequest read;
         read.op = AdminOp::read_param;
         read.motor = 0;
         read.param = param::mech_pos;
         trace.mark("read the hip's mech_pos");
         REQUIRE(rig.request(read)->status == AdminStatus::ok);
         trace.mark("zero the knee");
         REQUIRE(rig.simple(AdminOp::zero, 1)->status == AdminStatus::ok);
         rig.run(20 * kMs);
       },
       {}},
  };
}

}  // namespace

TEST_CASE("golden frame traces: the sim rig's scenarios send what they were recorded sending") {
  for (const Scenario& scenario : scenarios()) {
    DYNAMIC_SECTION(scenario.name) {
      auto knee = rig::motor("knee", 2, protocol::Model::rs03);
      if (scenario.tweak_knee) {
        scenario.tweak_knee(knee);
      }
      rig::Rig rig({rig::motor("hip", 1, protocol::Model::rs00), knee});
      rig::FrameTrace trace(rig);
      REQUIRE(rig.ready());
      scenario.run(rig, trace);
      const std::string difference = rig::compare_with_golden(ROBSTRIDE_GOLDEN_DIR, scenario.name, trace.lines());
      INFO(difference);
      CHECK(difference.empty());
    }
  }
}
