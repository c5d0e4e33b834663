// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "robstride/core/admin.hpp"
#include "robstride/dds/messages.hpp"

namespace robstride::client {

// The final (or a progress) answer to one admin request.
struct ReplyView {
  core::AdminStatus status = core::AdminStatus::rejected;
  std::string message;
  double value = 0;
  double expected = 0;
  std::array<std::uint8_t, 4> version{};
  struct Found {
    int id = 0;
    int host_id = 0;
    std::array<std::uint8_t, 8> uid{};
    bool mit = false;  // it answered in the MIT protocol (no uid, no host id)
  };
  std::vector<Found> found;
  int probed = 0;  // scan progress: probes sent of to_probe
  int to_probe = 0;

  [[nodiscard]] bool ok() const noexcept { return status == core::AdminStatus::ok; }
};

// Which motor a name or id is, as far as whoever carries out the requests knows it.
struct MotorIdentity {
  std::string name;   // the configured name (direct: the id as typed)
  std::string where;  // BUS:ID, or INTERFACE:ID
  int id = 0;
  std::string model;        // rs-00 …
  bool configured = false;  // the daemon's configuration names it (direct: never)
};

// Where an admin request goes: the daemon over DDS, or straight onto a free bus.
class Requester {
 public:
  Requester() = default;
  Requester(const Requester&) = delete;
  Requester& operator=(const Requester&) = delete;
  Requester(Requester&&) = delete;
  Requester& operator=(Requester&&) = delete;
  virtual ~Requester() = default;

  // Carries out `request` and returns its final reply; `progress` sees the others.
  // Nothing when whoever carries it out could not be reached.
  virtual std::optional<ReplyView> ask(robstride::dds::msg::Request request,
                                       const std::function<void(const ReplyView&)>& progress) = 0;
  std::optional<ReplyView> ask(const robstride::dds::msg::Request& request) { return ask(request, {}); }
  // Why ask() returned nothing, and what to do.
  [[nodiscard]] virtual std::string unreachable_message() const = 0;
  // `motor` (a name or BUS:ID; direct: a CAN id), or nothing when it names no motor.
  virtual std::optional<MotorIdentity> identify(const std::string& motor) = 0;
};

}  // namespace robstride::client
