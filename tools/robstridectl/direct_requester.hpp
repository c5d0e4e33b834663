// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>

#include "client_types.hpp"
#include "direct_link.hpp"
#include "exit_codes.hpp"
#include "robstride/can/bus_lock.hpp"
#include "robstride/core/admin.hpp"
#include "robstride/protocol/result.hpp"

namespace robstridectl {

// A CAN interface robstridectl drives itself, holding the interface's bus lock
// so that no daemon starts on it meanwhile.
struct DirectBus {
  robstride::can::BusLock lock;
  std::unique_ptr<robstride::can::Port> port;
};

struct DirectOptions {
  std::string interface;  // empty: go through the daemon
  std::string model = "rs-00";
  std::string host_id = "0xFD";
  int reply_timeout_ms = 100;
  std::string motor_protocol = "private";  // what the motor speaks: private or mit
  bool disable_owned_param_guard = false;  // param set may write run_mode, canTimeout and the setpoint refs
};

// Opens `interface` for direct use, or says why not: a daemon (or another tool) owns
// it, naming the PID, or the interface cannot be opened.
robstride::Result<DirectBus, std::string> open_direct_bus(const std::string& interface);

// Admin requests carried out straight on a bus (--direct IFACE): MOTOR is a CAN id
// (5, 0x05) or IFACE:ID; replies read as the daemon's do.
class DirectRequester final : public Requester {
 public:
  DirectRequester(DirectLink& link, std::string interface, std::uint8_t host_id, bool disable_owned_param_guard)
      : link_(link),
        interface_(std::move(interface)),
        host_id_(host_id),
        disable_owned_param_guard_(disable_owned_param_guard) {}

  std::optional<ReplyView> ask(robstride::dds::msg::Request request,
                               const std::function<void(const ReplyView&)>& progress) override;
  using Requester::ask;
  [[nodiscard]] std::string unreachable_message() const override;
  // What --model and the id say: direct mode cannot ask the motor its model.
  std::optional<MotorIdentity> identify(const std::string& motor) override;

  [[nodiscard]] DirectLink& link() noexcept { return link_; }
  [[nodiscard]] std::uint8_t host_id() const noexcept { return host_id_; }
  [[nodiscard]] const std::string& interface() const noexcept { return interface_; }

  // 5, 0x05 or ANY:5 → 5; nothing for what names no CAN id.
  static std::optional<std::uint8_t> parse_motor_id(const std::string& motor);
  // Why `motor`, which parse_motor_id refused, names no motor here.
  [[nodiscard]] std::string not_a_motor_id(const std::string& motor) const;

 private:
  DirectLink& link_;
  std::string interface_;
  std::uint8_t host_id_;
  bool disable_owned_param_guard_;
};

// Opens the options' interface and runs `body` with a requester on it; the exit code
// (usage or motor error, said on `err`, when the bus cannot be had).
int with_direct_requester(const DirectOptions& options, std::ostream& err,
                          const std::function<int(DirectRequester&)>& body);

}  // namespace robstridectl
