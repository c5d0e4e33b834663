// SPDX-License-Identifier: Apache-2.0
#include "robstride/can/error_frame.hpp"

#include <linux/can/error.h>

namespace robstride::can {

namespace {

void add(ErrorFrameReport& report, BusEventKind kind, std::uint32_t detail, std::int64_t now) noexcept {
  if (report.count < report.events.size()) {
    report.events[report.count++] = BusEvent{kind, detail, now};
  }
}

void set_state(ErrorFrameReport& report, BusState state) noexcept {
  // Several bits can arrive in one frame; keep the most severe.
  if (!report.has_state || static_cast<int>(state) > static_cast<int>(report.state)) {
    report.state = state;
    report.has_state = true;
  }
}

}  // namespace

ErrorFrameReport decode_error_frame(std::uint32_t error_class, const std::array<std::uint8_t, 8>& data,
                                    std::int64_t monotonic_ns) noexcept {
  ErrorFrameReport report;
  const auto now = monotonic_ns;
  if ((error_class & CAN_ERR_TX_TIMEOUT) != 0U) {
    add(report, BusEventKind::tx_timeout, 0, now);
  }
  if ((error_class & CAN_ERR_LOSTARB) != 0U) {
    add(report, BusEventKind::arbitration_lost, data[0], now);
  }
  if ((error_class & CAN_ERR_CRTL) != 0U) {
    const std::uint8_t ctrl = data[1];
    if ((ctrl & CAN_ERR_CRTL_RX_OVERFLOW) != 0U) {
      add(report, BusEventKind::rx_overflow, 0, now);
    }
    if ((ctrl & CAN_ERR_CRTL_TX_OVERFLOW) != 0U) {
      add(report, BusEventKind::tx_overflow, 0, now);
    }
    if ((ctrl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0U) {
      set_state(report, BusState::error_warning);
    }
    if ((ctrl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0U) {
      set_state(report, BusState::error_passive);
    }
    if ((ctrl & CAN_ERR_CRTL_ACTIVE) != 0U) {
      set_state(report, BusState::error_active);
    }
  }
  if ((error_class & CAN_ERR_PROT) != 0U) {
    add(report, BusEventKind::protocol_violation, data[2], now);
  }
  if ((error_class & CAN_ERR_TRX) != 0U) {
    add(report, BusEventKind::transceiver, data[4], now);
  }
  if ((error_class & CAN_ERR_ACK) != 0U) {
    add(report, BusEventKind::no_ack, 0, now);
  }
  if ((error_class & CAN_ERR_BUSOFF) != 0U) {
    set_state(report, BusState::bus_off);
  }
  if ((error_class & CAN_ERR_RESTARTED) != 0U) {
    add(report, BusEventKind::restarted, 0, now);
    report.state = BusState::error_active;
    report.has_state = true;
  }
  return report;
}

}  // namespace robstride::can
