// SPDX-License-Identifier: Apache-2.0
#include "robstride/can/port.hpp"

#include <fmt/format.h>

namespace robstride::can {

std::string_view bus_state_name(BusState state) noexcept {
  switch (state) {
    case BusState::error_active:
      return "error_active";
    case BusState::error_warning:
      return "error_warning";
    case BusState::error_passive:
      return "error_passive";
    case BusState::bus_off:
      return "bus_off";
    case BusState::down:
      return "down";
  }
  return "unknown";
}

std::string_view bus_event_name(BusEventKind kind) noexcept {
  switch (kind) {
    case BusEventKind::state_changed:
      return "state_changed";
    case BusEventKind::restarted:
      return "restarted";
    case BusEventKind::rx_overflow:
      return "rx_overflow";
    case BusEventKind::tx_overflow:
      return "tx_overflow";
    case BusEventKind::tx_timeout:
      return "tx_timeout";
    case BusEventKind::no_ack:
      return "no_ack";
    case BusEventKind::protocol_violation:
      return "protocol_violation";
    case BusEventKind::transceiver:
      return "transceiver";
    case BusEventKind::arbitration_lost:
      return "arbitration_lost";
    case BusEventKind::interface_down:
      return "interface_down";
    case BusEventKind::interface_up:
      return "interface_up";
    case BusEventKind::interface_gone:
      return "interface_gone";
    case BusEventKind::reopened:
      return "reopened";
  }
  return "unknown";
}

std::string describe_bus_event(const BusEvent& event) {
  const std::string_view name = bus_event_name(event.kind);
  switch (event.kind) {
    case BusEventKind::state_changed:
      return fmt::format("{}: {}", name, bus_state_name(static_cast<BusState>(event.detail)));
    case BusEventKind::rx_overflow:
      return fmt::format("{}: {} dropped received frames", name,
                         event.detail == 1 ? "the kernel's socket queue" : "the controller");
    case BusEventKind::protocol_violation:
    case BusEventKind::transceiver:
      return fmt::format("{}: 0x{:02X}", name, event.detail);
    default:
      return std::string(name);
  }
}

}  // namespace robstride::can
