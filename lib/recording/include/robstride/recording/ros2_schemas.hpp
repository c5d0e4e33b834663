// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string_view>

#include "robstride/client/daemon_client.hpp"

namespace robstride::recording {

// A topic's ROS 2 type and its definition in the ros2msg encoding: the shipped .msg, then each
// type it uses after a divider line and "MSG: robstride_msgs/TYPE".
struct Ros2Schema {
  std::string_view name;        // robstride_msgs/msg/BusState
  std::string_view definition;  // ros2msg
};

Ros2Schema ros2_schema(client::DaemonClient::Recorded topic) noexcept;

}  // namespace robstride::recording
