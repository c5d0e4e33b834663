// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <linux/can/error.h>

#include "robstride/can/error_frame.hpp"

using namespace robstride::can;

namespace {

bool has_event(const ErrorFrameReport& r, BusEventKind kind) {
  for (std::size_t i = 0; i < r.count; ++i) {
    if (r.events[i].kind == kind) {
      return true;
    }
  }
  return false;
}

}  // namespace

TEST_CASE("controller warning and passive levels set the bus state") {
  std::array<std::uint8_t, 8> data{};
  data[1] = CAN_ERR_CRTL_TX_WARNING;
  auto r = decode_error_frame(CAN_ERR_CRTL, data, 5);
  CHECK(r.has_state);
  CHECK(r.state == BusState::error_warning);

  data[1] = CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_WARNING;
  r = decode_error_frame(CAN_ERR_CRTL, data, 5);
  CHECK(r.state == BusState::error_passive);

  data[1] = CAN_ERR_CRTL_ACTIVE;
  r = decode_error_frame(CAN_ERR_CRTL, data, 5);
  CHECK(r.state == BusState::error_active);
}

TEST_CASE("bus-off and restart") {
  const std::array<std::uint8_t, 8> none{};
  auto r = decode_error_frame(CAN_ERR_BUSOFF, none, 7);
  CHECK(r.state == BusState::bus_off);
  r = decode_error_frame(CAN_ERR_RESTARTED, none, 7);
  CHECK(has_event(r, BusEventKind::restarted));
  CHECK(r.state == BusState::error_active);
}

TEST_CASE("overflows, timeouts, missing acks and protocol errors become events with their details") {
  std::array<std::uint8_t, 8> data{};
  data[1] = CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW;
  data[2] = CAN_ERR_PROT_STUFF;
  const auto r = decode_error_frame(CAN_ERR_CRTL | CAN_ERR_TX_TIMEOUT | CAN_ERR_ACK | CAN_ERR_PROT, data, 9);
  CHECK(has_event(r, BusEventKind::rx_overflow));
  CHECK(has_event(r, BusEventKind::tx_overflow));
  CHECK(has_event(r, BusEventKind::tx_timeout));
  CHECK(has_event(r, BusEventKind::no_ack));
  REQUIRE(has_event(r, BusEventKind::protocol_violation));
  CHECK_FALSE(r.has_state);
  for (std::size_t i = 0; i < r.count; ++i) {
    CHECK(r.events[i].monotonic_ns == 9);
    if (r.events[i].kind == BusEventKind::protocol_violation) {
      CHECK(r.events[i].detail == CAN_ERR_PROT_STUFF);
    }
  }
}

TEST_CASE("an error frame with no known bits reports nothing") {
  const auto r = decode_error_frame(0, {}, 0);
  CHECK(r.count == 0);
  CHECK_FALSE(r.has_state);
}

TEST_CASE("a bus event is described with what its detail says") {
  using robstride::can::BusEvent;
  using robstride::can::BusEventKind;
  using robstride::can::BusState;
  using robstride::can::describe_bus_event;
  CHECK(
      describe_bus_event(BusEvent{BusEventKind::state_changed, static_cast<std::uint32_t>(BusState::error_passive)}) ==
      "state_changed: error_passive");
  CHECK(describe_bus_event(BusEvent{BusEventKind::rx_overflow, 1}) ==
        "rx_overflow: the kernel's socket queue dropped received frames");
  CHECK(describe_bus_event(BusEvent{BusEventKind::protocol_violation, 0x0A}) == "protocol_violation: 0x0A");
  CHECK(describe_bus_event(BusEvent{BusEventKind::no_ack}) == "no_ack");
}
