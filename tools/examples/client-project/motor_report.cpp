// SPDX-License-Identifier: Apache-2.0
// Prints every motor robstrided runs, with its state, and reads one parameter of each: a program
// of your own on the client library (find_package(robstride_client), docs/client-library.md).
//
//   motor_report [PREFIX [DOMAIN]]      e.g. motor_report rt/robstride/ 0
#include <cstdlib>
#include <iostream>
#include <string>

#include "robstride/client/daemon_client.hpp"
#include "robstride/client/json.hpp"
#include "robstride/core/admin.hpp"
#include "robstride/dds/wire.hpp"
#include "robstride/protocol/firmware.hpp"

namespace client = robstride::client;
namespace core = robstride::core;
namespace dds = robstride::dds;

int main(int argc, char** argv) {
  const std::string prefix = argc > 1 ? argv[1] : "rt/robstride/";
  const int domain = argc > 2 ? std::atoi(argv[2]) : 0;
  try {
    client::DaemonClient daemon(domain, prefix, 5.0, nullptr, "motor_report");
    const auto buses = daemon.buses();
    if (buses.empty()) {
      std::cerr << "motor_report: " << daemon.unreachable_message() << '\n';
      return 3;
    }
    for (const client::BusView& bus : buses) {
      for (const client::MotorView& motor : bus.motors) {
        std::cout << client::where(motor) << ' ' << motor.name << ' ' << client::lifecycle_name(motor.lifecycle)
                  << " mode " << client::mode_name(motor.mode) << " position " << motor.position << " rad\n";
        dds::msg::Request read{};
        read.op = dds::wire::to_wire(core::AdminOp::read_param);
        dds::set_text(read.motor, motor.name);
        read.param = robstride::protocol::param_index::loc_kp;
        const auto reply = daemon.ask(read);
        std::cout << "  " << (reply ? reply->message : daemon.unreachable_message()) << '\n';
      }
    }
    std::cout << client::bus_json(buses.front()).dump() << '\n';
    for (const std::string& warning : daemon.take_warnings()) {
      std::cerr << "motor_report: " << warning << '\n';
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "motor_report: " << e.what() << '\n';
    return 1;
  }
}
