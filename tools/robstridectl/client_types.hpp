// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <ostream>

#include "robstride/client/daemon_client.hpp"
#include "robstride/client/requester.hpp"
#include "robstride/client/views.hpp"

// The client library's types, by the names robstridectl's commands use.
namespace robstridectl {

using robstride::client::BusView;
using robstride::client::DaemonClient;
using robstride::client::DiagnosticsView;
using robstride::client::EventView;
using robstride::client::lifecycle_name;
using robstride::client::mode_name;
using robstride::client::MotorIdentity;
using robstride::client::MotorView;
using robstride::client::ReplyView;
using robstride::client::Requester;

// What the client saw that the user should hear (another process on the daemon's topics), on `err`.
inline void print_warnings(DaemonClient& client, std::ostream& err) {
  for (const auto& warning : client.take_warnings()) {
    err << "robstridectl: " << warning << '\n';
  }
}

}  // namespace robstridectl
