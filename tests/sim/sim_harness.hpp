// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <vector>

#include "robstride/clock/clock.hpp"
#include "robstride/protocol/codec.hpp"
#include "robstride/sim/sim_bus.hpp"

namespace sim_test {

namespace rp = robstride::protocol;
namespace rs = robstride::sim;

constexpr std::uint8_t kHost = 0xFD;
constexpr std::int64_t kMs = 1'000'000;

// A sim bus on a manual clock with one connected host port: send frames,
// run simulated time, read back what the motors answered.
class Harness {
 public:
  explicit Harness(rs::SimBusConfig config = {}) : bus_(std::move(config), clock_) {}

  rs::Motor& add(rp::Model model, std::uint8_t id) { return add(rs::default_motor_config(model, id)); }
  rs::Motor& add(const rs::MotorConfig& config) {
    rs::Motor& m = bus_.add_motor(config);
    specs_.emplace_back(config.id, config.spec);
    return m;
  }

  void send(const rp::Message& message, rp::Model model = rp::Model::rs00) {
    ensure_port();
    const auto frame = rp::encode(message, rp::manual_ranges(model));
    REQUIRE(frame.ok());
    REQUIRE(port_->send(frame.value()) == robstride::can::SendStatus::sent);
  }

  void send_frame(const rp::CanFrame& frame) {
    ensure_port();
    REQUIRE(port_->send(frame) == robstride::can::SendStatus::sent);
  }

  // Runs the bus for `ns` of simulated time and returns the frames the host got.
  std::vector<robstride::can::ReceivedFrame> run(std::int64_t ns) {
    ensure_port();
    bus_.run_until(bus_.now_ns() + ns);
    std::vector<robstride::can::ReceivedFrame> out;
    std::array<robstride::can::ReceivedFrame, 64> got{};
    for (std::size_t n = port_->receive(got); n > 0; n = port_->receive(got)) {
      out.insert(out.end(), got.begin(), got.begin() + static_cast<std::ptrdiff_t>(n));
    }
    return out;
  }

  // Decoded replies of `ns` of running.
  std::vector<rp::Message> replies(std::int64_t ns) {
    std::vector<rp::Message> out;
    for (const auto& f : run(ns)) {
      const auto decoded = rp::decode_reply(f.frame, spec_for(rp::motor_id_of(f.frame, rp::Direction::to_host)));
      REQUIRE(decoded.ok());
      out.push_back(decoded.value());
    }
    return out;
  }

  template <typename T>
  std::vector<T> replies_of(std::int64_t ns) {
    std::vector<T> out;
    for (const auto& m : replies(ns)) {
      if (std::holds_alternative<T>(m)) {
        out.push_back(std::get<T>(m));
      }
    }
    return out;
  }

  // Polls one feedback frame: a type-18 write of cur_filt_gain's default
  // changes nothing and, like every write, is answered by type 2.
  rp::Feedback feedback(std::uint8_t id, rp::Model model = rp::Model::rs00) {
    send(rp::ParamWrite{kHost, id, 0x7014, rp::pack_param_value(rp::ParamType::f32, 0.1).value()}, model);
    const auto fbs = replies_of<rp::Feedback>(2 * kMs);
    REQUIRE(fbs.size() == 1);
    return fbs.front();
  }

  double read(std::uint8_t id, std::uint16_t index, rp::Model model = rp::Model::rs00) {
    send(rp::ParamRead{kHost, id, index}, model);
    const auto r = replies_of<rp::ParamReadReply>(2 * kMs);
    REQUIRE(r.size() == 1);
    REQUIRE(r[0].ok());
    return rp::unpack_param_value(rp::find_parameter(index)->type, r[0].value);
  }

  void write(std::uint8_t id, std::string_view name, double value, rp::Model model = rp::Model::rs00) {
    const rp::ParamInfo* info = rp::find_parameter(name);
    REQUIRE(info != nullptr);
    send(rp::ParamWrite{kHost, id, info->index, rp::pack_param_value(info->type, value).value()}, model);
    run(2 * kMs);
  }

  rs::SimBus& bus() { return bus_; }
  robstride::ManualClock& clock() { return clock_; }
  robstride::can::Port& port() {
    ensure_port();
    return *port_;
  }

 private:
  void ensure_port() {
    if (!port_) {
      port_ = bus_.connect("host");
    }
  }

  rp::ModelSpec spec_for(std::uint8_t id) const {
    for (const auto& [motor, spec] : specs_) {
      if (motor == id) {
        return spec;
      }
    }
    return rp::model_spec(rp::Model::rs00);
  }

  robstride::ManualClock clock_;
  rs::SimBus bus_;
  std::unique_ptr<robstride::can::Port> port_;
  std::vector<std::pair<std::uint8_t, rp::ModelSpec>> specs_;
};

}  // namespace sim_test
